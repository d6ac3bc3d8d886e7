// `krajina lab`: the thesis's chapter 4 end to end (README "The lab"). Each experiment measures in-process
// and writes CSV files (and images) into DIR/<name>/; scripts/lab/report.py then draws the plots, computes
// the image metrics and writes DIR/report.md and DIR/report.html. An experiment is done when
// DIR/<name>/status.json exists (written last): a rerun skips it unless --force.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app.h"
#include "krajina/core/heightfield.h"

namespace krajina::gl {
class HeadlessContext;
}

namespace krajina::app {

// Thrown out of LabProgress::step when Ctrl-C was pressed: the experiment in flight is dropped.
struct LabInterrupted : std::runtime_error {
  LabInterrupted() : std::runtime_error("interrupted") {}
};

// The progress line: on a terminal one line redrawn (experiment, step, ETA); otherwise a plain line whenever
// the step's label changes.
class LabProgress {
 public:
  explicit LabProgress(bool tty) : tty_(tty) {}
  void beginExperiment(const std::string& name, int index, int count);
  // Step k of n (0-based k) of the current experiment; throws LabInterrupted after Ctrl-C.
  void step(const std::string& label, int k, int n);
  void endExperiment(const std::string& result);

 private:
  bool tty_;
  std::string experiment_, last_label_;
  int index_ = 0, count_ = 0;
  std::chrono::steady_clock::time_point started_;
};

// What an experiment gets: the output folder, the lab's terrain, the settings, a GL context on demand.
struct LabRun {
  AppContext& app;
  std::filesystem::path dir;  // DIR/<name>/, created empty
  TerrainOptions terrain;     // the lab's terrain (loadTerrain(app, terrain) is cached)
  std::shared_ptr<const Heightfield> field;
  bool quick = false;
  LabProgress& progress;
  std::function<gl::HeadlessContext&()> context;
  nlohmann::json settings;  // the experiment records what it ran with; goes into status.json
  std::string path(const std::string& name) const { return (dir / name).string(); }
};

struct LabExperiment {
  std::string name, title;
  int min_samples = 0;  // the heightmap's smaller side must be at least this
  // Empty when the experiment can run on this build; otherwise why not (e.g. "needs --method roam").
  std::function<std::string()> unavailable;
  std::function<void(LabRun&)> run;
};

// In report order.
const std::vector<LabExperiment>& labExperiments();

// The experiments, by file.
void labTable2(LabRun& run);
void labTable3(LabRun& run);
void labGraph1(LabRun& run);
void labGraph2(LabRun& run);
// Why graph2 cannot run on this build (no ROAM, or no ROAM segment parameter); empty when it can.
std::string labGraph2Unavailable();
void labGraph3(LabRun& run);
void labMethods(LabRun& run);
void labScaling(LabRun& run);
void labSky(LabRun& run);
void labFig41(LabRun& run);

// "needs --method roam" unless the method registry (lodMethodNames) has ROAM.
std::string labNeedsRoam();

// Shared by the experiments.
double labMedian(std::vector<double> v);
// Throws InternalError when the context recorded OpenGL errors during `what`.
void labCheckGl(gl::HeadlessContext& ctx, const char* what);

}  // namespace krajina::app
