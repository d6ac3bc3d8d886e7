// `krajina generate`: the built-in landscape as a 16-bit PNG carrying its spacing and height range, so
// `krajina render out.png` shows the same terrain as `krajina render`.
#include <chrono>
#include <limits>

#include <fmt/format.h>

#include "app.h"

namespace krajina::app {

void registerGenerate(CLI::App& root, AppContext& app) {
  auto opt = std::make_shared<TerrainOptions>();
  auto output = std::make_shared<std::string>();
  CLI::App* cmd = root.add_subcommand("generate", "Write the procedural landscape as a 16-bit PNG heightmap");
  cmd->add_option("-o,--output", *output, "Output PNG")->required();
  cmd->add_option("--size", opt->size, "Samples per side (17..16385; default 1025)");
  cmd->add_option("--seed", opt->seed, "Seed (default 1), 0..2^63-1")
      ->check(CLI::Range(std::int64_t(0), std::numeric_limits<std::int64_t>::max()));
  cmd->add_option("--spacing", opt->spacing_m, "Metres per sample (default 10)")
      ->check(finiteRange(1e-3, 1e5));
  cmd->add_option("--height-range", opt->height_range_m, "Relief in metres (default 1000)")
      ->check(finiteRange(1e-3, 1e6));
  addMaxGibOption(*cmd, *opt);
  cmd->callback([&app, opt, output] {
    app.loadSettings();
    checkOutput(*output);
    const auto t0 = std::chrono::steady_clock::now();
    auto field = loadTerrain(app, *opt);  // no path: the generator
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (auto st = saveHeightmapPng16(*output, *field); !st) throw UsageError(st.error().message);
    if (!app.quiet)
      fmt::print("wrote {} ({}x{}, {} m spacing, heights {:.1f}..{:.1f} m; generated in {:.0f} ms)\n",
                 *output, field->width(), field->height(), field->spacing(), field->minHeight(),
                 field->maxHeight(), ms);
  });
}

}  // namespace krajina::app
