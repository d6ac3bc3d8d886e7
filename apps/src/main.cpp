// krajina: one program, subcommands (README "Command line"). Exit codes: 0 success, 2 bad input or usage (one
// line on stderr), 1 internal error.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "app.h"

int main(int argc, char** argv) {
  using namespace krajina::app;
  AppContext app;
  CLI::App root{"krajina — a real-time 3D landscape renderer and a lab for terrain level-of-detail methods",
                "krajina"};
  root.set_version_flag("--version", std::string("krajina ") + KRAJINA_VERSION);
  root.add_option("--config", app.config_path, "Settings file (TOML, see docs/settings.md)")
      ->check(CLI::ExistingFile);
  root.fallthrough();  // root options (--config) may follow the subcommand: subcommands inherit this
  root.require_subcommand(0, 1);
  registerView(root, app);
  registerRender(root, app);
  registerInfo(root, app);
  registerGenerate(root, app);
  registerMesh(root, app);
  registerBench(root, app);
  registerSun(root, app);
  registerSky(root, app);
  registerBake(root, app);
  registerLab(root, app);
  registerBenchBake(*root.get_subcommand("bench"), app);
  registerBenchRoam(*root.get_subcommand("bench"), app);
  // `krajina [options] [HEIGHTMAP]` without a subcommand is `krajina view ...`.
  std::vector<std::string> args(argv + 1, argv + argc);
  bool has_command = false;
  for (const std::string& a : args) {
    if (a == "-h" || a == "--help" || a == "--version") has_command = true;
    for (const CLI::App* sub : root.get_subcommands({})) has_command |= (a == sub->get_name());
  }
  if (!has_command) args.insert(args.begin(), "view");
  std::vector<char*> argv2{argv[0]};
  for (std::string& a : args) argv2.push_back(a.data());
  try {
    root.parse(int(argv2.size()), argv2.data());
  } catch (const CLI::Success& e) {
    return root.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "krajina: {}\n", e.what());
    if (e.get_exit_code() != 0) fmt::print(stderr, "Run 'krajina --help' for usage.\n");
    return e.get_exit_code() == 0 ? 0 : 2;
  } catch (const UsageError& e) {
    fmt::print(stderr, "krajina: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "krajina: internal error: {}\n", e.what());
    return 1;
  }
  return 0;
}
