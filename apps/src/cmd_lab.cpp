// `krajina lab [HEIGHTMAP] --out DIR [--only E1,E2…] [--quick] [--force]`: runs the experiments (lab.h), then
// scripts/lab/report.py for the plots, the image metrics and the report.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <set>
#include <thread>

#include <fmt/format.h>

#include "krajina/core/file_io.h"
#include "krajina/core/lod.h"
#include "krajina/gl/context.h"
#include "lab.h"

#ifndef KRAJINA_SOURCE_DIR
#define KRAJINA_SOURCE_DIR "."
#endif

namespace krajina::app {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void onInterrupt(int) {
  g_interrupted = true;
}

std::string formatDuration(double s) {
  if (s < 60) return fmt::format("{:.0f} s", s);
  return fmt::format("{}m{:02d}s", int(s) / 60, int(s) % 60);
}

}  // namespace

void LabProgress::beginExperiment(const std::string& name, int index, int count) {
  experiment_ = name;
  index_ = index;
  count_ = count;
  last_label_.clear();
  started_ = std::chrono::steady_clock::now();
  if (!tty_) fmt::print("lab [{}/{}] {}: started\n", index + 1, count, name);
  std::fflush(stdout);
}

void LabProgress::step(const std::string& label, int k, int n) {
  if (g_interrupted) throw LabInterrupted();
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  if (tty_) {
    const double frac = n > 0 ? double(k) / double(n) : 0.0;
    const std::string eta = frac > 0.02 ? formatDuration(elapsed * (1 - frac) / frac) : std::string("?");
    const int bar = 20, full = int(frac * bar);
    fmt::print("\r\033[K[{}/{}] {:<8} [{}{}] {:3.0f}% {} · ETA {}", index_ + 1, count_, experiment_,
               std::string(std::size_t(full), '#'), std::string(std::size_t(bar - full), '.'), 100 * frac,
               label, eta);
  } else if (label != last_label_) {
    fmt::print("lab [{}/{}] {}: {} ({}/{}, {:.1f} s)\n", index_ + 1, count_, experiment_, label, k + 1, n,
               elapsed);
  }
  last_label_ = label;
  std::fflush(stdout);
}

void LabProgress::endExperiment(const std::string& result) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  if (tty_) fmt::print("\r\033[K");
  fmt::print("lab [{}/{}] {}: {} ({})\n", index_ + 1, count_, experiment_, result, formatDuration(elapsed));
  std::fflush(stdout);
}

double labMedian(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

void labCheckGl(gl::HeadlessContext& ctx, const char* what) {
  if (ctx.debug().errorCount() != 0)
    throw InternalError(fmt::format("{} OpenGL errors during {}", ctx.debug().errorCount(), what));
}

std::string labNeedsRoam() {
  const auto names = lodMethodNames();
  return std::find(names.begin(), names.end(), "roam") != names.end() ? std::string()
                                                                      : std::string("needs --method roam");
}

const std::vector<LabExperiment>& labExperiments() {
  static const std::vector<LabExperiment> experiments = {
      {"table2", "Table 2: the nested rings' duplicate-vertex searches", 65, {}, labTable2},
      {"table3", "Table 3: preprocessing times", 65, {}, labTable3},
      {"graph1", "Graph 1: ROAM's adaptation time against triangles", 129, labNeedsRoam, labGraph1},
      {"graph2", "Graph 2: ROAM with 8, 16 and 32 segments", 129, labGraph2Unavailable, labGraph2},
      {"graph3", "Graph 3: FPS of the thesis's own method along the automatic camera", 129, {}, labGraph3},
      {"methods",
       "Every LOD method along the automatic camera: cost, error, image quality, popping",
       129,
       {},
       labMethods},
      {"scaling", "Scaling with the map size", 65, {}, labScaling},
      {"sky", "Sky models and tiers: cost and difference to the physical CPU reference", 0, {}, labSky},
      {"fig41", "Figure 4.1: the thesis's three sky colourings", 65, {}, labFig41},
  };
  return experiments;
}

namespace {

struct LabOptions {
  TerrainOptions terrain;
  std::string out;
  std::vector<std::string> only;
  bool quick = false;
  bool force = false;
  bool no_report = false;
  std::string note;
};

std::string commandOutput(const std::string& command) {
  std::string out;
  if (FILE* p = popen(command.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  return "unknown";
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// The out folder exists and takes files, or a UsageError naming it.
void prepareOut(const std::filesystem::path& out) {
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || !std::filesystem::is_directory(out))
    throw UsageError(fmt::format("--out {}: cannot create the directory ({})", out.string(),
                                 ec ? ec.message() : "not a directory"));
  const std::filesystem::path probe = out / ".krajina-lab-probe";
  if (auto st = writeWholeFile(probe.string(), std::string_view("probe\n")); !st)
    throw UsageError(fmt::format("--out {}: not writable ({})", out.string(), st.error().message));
  std::filesystem::remove(probe, ec);
}

std::string pythonInterpreter() {
  if (const char* p = std::getenv("KRAJINA_PYTHON"); p && *p) return p;
  // Debian's python3-matplotlib and python3-skimage live under the system interpreter (a pyenv or venv
  // python3 earlier on PATH would not see them).
  if (std::filesystem::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

void runLab(AppContext& app, const LabOptions& o) {
  app.loadSettings();
  const auto& all = labExperiments();
  // Which experiments, all checked before any work.
  std::vector<const LabExperiment*> selected;
  if (o.only.empty()) {
    for (const auto& e : all) selected.push_back(&e);
  } else {
    std::set<std::string> wanted;
    for (const std::string& name : o.only) {
      const auto it = std::find_if(all.begin(), all.end(), [&](const auto& e) { return e.name == name; });
      if (it == all.end()) {
        std::string known;
        for (const auto& e : all) known += (known.empty() ? "" : ", ") + e.name;
        throw UsageError(fmt::format("--only: unknown experiment '{}' (known: {})", name, known));
      }
      wanted.insert(name);
    }
    for (const auto& e : all)
      if (wanted.count(e.name)) selected.push_back(&e);
  }
  const std::filesystem::path out(o.out);
  prepareOut(out);

  TerrainOptions terrain = o.terrain;
  // The thesis measured on 1025² (its chapter 4); --quick a small map.
  if (terrain.path.empty() && !terrain.size) terrain.size = o.quick ? 257 : 1025;
  const auto field = loadTerrain(app, terrain);
  const int side = std::min(field->width(), field->height());
  for (const LabExperiment* e : selected)
    if (side < e->min_samples)
      throw UsageError(fmt::format("{}: {}x{} samples is too small for experiment {} (needs at least {}x{})",
                                   terrain.path.empty() ? std::string("built-in landscape") : terrain.path,
                                   field->width(), field->height(), e->name, e->min_samples, e->min_samples));

  std::unique_ptr<gl::HeadlessContext> ctx;
  auto context = [&]() -> gl::HeadlessContext& {
    if (!ctx) {
      auto c = gl::HeadlessContext::create();
      if (!c) throw InternalError(c.error().message);
      ctx = std::move(*c);
    }
    return *ctx;
  };

  const std::string commit = commandOutput(
      fmt::format("git -C {} rev-parse --short HEAD 2>/dev/null", shellQuote(KRAJINA_SOURCE_DIR)));
  // Before the experiments write (a committed run's own files are tracked).
  const bool dirty =
      !commandOutput(fmt::format("git -C {} status --porcelain --untracked-files=no 2>/dev/null",
                                 shellQuote(KRAJINA_SOURCE_DIR)))
           .empty();
  g_interrupted = false;
  auto previous = std::signal(SIGINT, onInterrupt);
  LabProgress progress(isatty(STDOUT_FILENO) != 0);
  int failed = 0;
  bool interrupted = false;
  for (std::size_t k = 0; k < selected.size() && !interrupted; ++k) {
    const LabExperiment& e = *selected[k];
    const std::filesystem::path dir = out / e.name;
    const std::filesystem::path status_path = dir / "status.json";
    progress.beginExperiment(e.name, int(k), int(selected.size()));
    nlohmann::json status;
    status["name"] = e.name;
    status["title"] = e.title;
    if (!o.force && std::filesystem::exists(status_path)) {
      try {
        std::ifstream in(status_path);
        const nlohmann::json old = nlohmann::json::parse(in);
        if (old.value("status", "") == "ok") {
          progress.endExperiment("done before, skipped (--force reruns it)");
          continue;
        }
      } catch (const std::exception&) {  // unreadable: run again
      }
    }
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    std::filesystem::create_directories(dir, ec);
    if (ec) throw UsageError(fmt::format("{}: cannot create ({})", dir.string(), ec.message()));
    const auto t0 = std::chrono::steady_clock::now();
    if (const std::string why = e.unavailable ? e.unavailable() : std::string(); !why.empty()) {
      status["status"] = "not available";
      status["error"] = why;
      progress.endExperiment("not available: " + why);
    } else {
      LabRun run{app, dir, terrain, field, o.quick, progress, context, {}};
      try {
        e.run(run);
        status["status"] = "ok";
        progress.endExperiment("ok");
      } catch (const LabInterrupted&) {
        std::filesystem::remove_all(dir, ec);  // half an experiment is no result
        interrupted = true;
        progress.endExperiment("interrupted (dropped; the finished experiments are kept)");
        break;
      } catch (const std::exception& err) {
        status["status"] = "failed";
        status["error"] = err.what();
        ++failed;
        progress.endExperiment(fmt::format("FAILED: {}", err.what()));
      }
      status["settings"] = run.settings;
    }
    status["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    status["date"] = utcNow();
    status["commit"] = commit;
    writeTextFile(status_path.string(), status.dump(2) + "\n");
  }
  std::signal(SIGINT, previous);
  if (interrupted) {
    fmt::print(stderr, "krajina: lab interrupted by Ctrl-C; rerun the same command to go on\n");
    ctx.reset();
    std::exit(130);  // the shell's code for SIGINT
  }

  // The machine and the run, for the report.
  nlohmann::json meta;
  meta["date"] = utcNow();
  meta["cpu"] = cpuModel();
  meta["cores"] = std::thread::hardware_concurrency();
  meta["gl_renderer"] = context().info().renderer;
  meta["gl_version"] = context().info().version;
  meta["commit"] = commit;
  meta["dirty"] = dirty;
  meta["version"] = KRAJINA_VERSION;
  meta["quick"] = o.quick;
  const std::string source = !terrain.path.empty() ? terrain.path : app.settings.terrain.source;
  meta["heightmap"] =
      !source.empty() ? source
                      : fmt::format("built-in landscape, seed {}",
                                    terrain.seed ? std::uint64_t(*terrain.seed) : app.settings.terrain.seed);
  meta["terrain"] = {{"width", field->width()}, {"height", field->height()}, {"spacing_m", field->spacing()}};
  meta["methods"] = lodMethodNames();
  if (!o.note.empty()) meta["note"] = o.note;
  meta["load_average"] = commandOutput("cut -d' ' -f1-3 /proc/loadavg 2>/dev/null");
  writeTextFile((out / "meta.json").string(), meta.dump(2) + "\n");

  if (!o.no_report) {
    const std::string script = std::string(KRAJINA_SOURCE_DIR) + "/scripts/lab/report.py";
    const std::string cmd = fmt::format("{} {} {}", shellQuote(pythonInterpreter()), shellQuote(script),
                                        shellQuote(out.string()));
    fmt::print("lab: report: {}\n", cmd);
    std::fflush(stdout);
    const int rc = std::system(cmd.c_str());
    if (rc != 0)
      throw InternalError(
          fmt::format("the report script failed (exit {}); it needs python3-matplotlib and python3-skimage "
                      "(scripts/install-deps.sh)",
                      rc));
    fmt::print("lab: wrote {} and {}\n", (out / "report.md").string(), (out / "report.html").string());
  }
  if (failed > 0)
    throw InternalError(
        fmt::format("{} experiment(s) failed; their errors are in {}", failed,
                    o.no_report ? (out / "*/status.json").string() : (out / "report.md").string()));
}

}  // namespace

void registerLab(CLI::App& root, AppContext& app) {
  auto opt = std::make_shared<LabOptions>();
  CLI::App* cmd = root.add_subcommand(
      "lab",
      "Run the thesis's chapter-4 experiments for every method: CSV, plots, report.md and report.html");
  addTerrainOptions(*cmd, opt->terrain);
  cmd->add_option("--out", opt->out, "Output directory")->required();
  std::string names;
  for (const auto& e : labExperiments()) names += (names.empty() ? "" : ",") + e.name;
  cmd->add_option("--only", opt->only, "Only these experiments: " + names)->delimiter(',');
  cmd->add_flag("--quick", opt->quick, "Small maps, images and runs (about a minute)");
  cmd->add_flag("--force", opt->force, "Rerun experiments whose results exist");
  cmd->add_flag("--no-report", opt->no_report, "Only the measurements (no plots or report)");
  cmd->add_option("--note", opt->note, "A line for the report's header (e.g. what else ran on the machine)");
  cmd->callback([&app, opt] { runLab(app, *opt); });
}

}  // namespace krajina::app
