// The lab's LOD experiments (lab.h): table2, graph1, graph2, graph3, methods, scaling. The methods come from
// the registry (lodMethodNames), so a method that lands later is measured without a change here.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "bake_bench.h"
#include "krajina/core/lod_checks.h"
#include "krajina/core/rings.h"
#include "krajina/core/views.h"
#include "krajina/gl/context.h"
#include "krajina/gl/render_target.h"
#include "krajina/gl/renderer.h"
#include "lab.h"
#include "render_common.h"
#include "scene_options.h"

namespace krajina::app {
namespace {

std::string num(double v) {
  return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string();
}

double maxOf(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

// The thesis's automatic camera, sampled finely: its two laps cut into kPathSteps steps (~2 m each on a 1025²
// map of 10 m spacing), frame f of `frames` at step f·kPathSteps/frames; sub_step 1 is the next step
// (popping).
constexpr int kPathSteps = 16384;
Camera labCamera(const Heightfield& field, int frame, int frames, int sub_step = 0) {
  return flightCamera(field, int(std::int64_t(frame) * kPathSteps / frames) + sub_step, kPathSteps);
}

// A method built for the lab: rings to a triangle budget (the viewer's default; held to a τ on a rough map
// they reach millions of triangles), every other method with its defaults.
PreparedTerrain labPrepare(LabRun& run, const std::string& method, float tau) {
  MethodOptions m;
  m.method = method;
  m.error_px = tau;
  m.ring_layout = "budget";
  return prepareTerrain(run.app, run.terrain, m, 1024, 768);
}

// Renders one frame into `target`; returns the wall time from select to glFinish and the GPU's terrain time.
struct FrameTimes {
  double select_ms = 0, frame_ms = 0, gpu_terrain_ms = 0;
};
FrameTimes renderFrame(gl::Renderer& renderer, LodMethod& method, float tau, gl::FrameSettings& fs,
                       gl::RenderTarget& target, DrawList& list) {
  FrameTimes t;
  const auto t0 = std::chrono::steady_clock::now();
  method.select(View::fromCamera(fs.camera, fs.width_px, fs.height_px), tau, list);
  t.select_ms = msSince(t0);
  target.bind();
  const gl::GpuTimings gpu = renderer.render(fs, list, true);
  glFinish();
  t.frame_ms = msSince(t0);
  t.gpu_terrain_ms = gpu.terrain_ms;
  return t;
}

}  // namespace

// ---- table2: measureRingTable2 beside thesisTable2 ----
void labTable2(LabRun& run) {
  const int reps = run.quick ? 1 : 9;
  run.settings = {{"repetitions", reps}, {"layout", "thesis: 6 levels of 32 steps"}};
  run.progress.step("six duplicate searches", 0, 1);
  const std::vector<RingTable2Row> rows = measureRingTable2(*run.field, reps);
  std::string csv =
      "search,vertices,triangles,memory_kB_thesis_layout,memory_kB_krajina,build_ms,update_ms,"
      "thesis_vertices,thesis_memory_kB,thesis_build_ms_e5200,thesis_update_ms_e5200\n";
  for (const RingTable2Row& r : rows) {
    const auto t = std::find_if(thesisTable2().begin(), thesisTable2().end(),
                                [&](const ThesisTable2Row& x) { return x.search == r.search; });
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", ringDuplicateSearchName(r.search), r.vertices,
                       r.triangles, num(r.thesisMemory_kB), num(r.memory_kB), num(r.buildMs), num(r.updateMs),
                       t->vertices, t->memory_kB, t->build_ms, t->update_ms);
  }
  writeTextFile(run.path("table2.csv"), csv);
}

// ---- graph1, graph2: ROAM's adaptation time against triangles (they run once the registry has "roam") ----

// ROAM's segment count (the thesis's 8, 16, 32), set when this build's LodConfig has the field: false when
// not. A template, so that the branch naming the field is only compiled where the field exists.
template <typename Config>
bool setRoamSegments(Config& config, int segments) {
  if constexpr (requires { config.roamSegments; }) {
    config.roamSegments = segments;
    return true;
  } else {
    return false;
  }
}

// Per τ: ROAM built with `config`, the median and max adaptation (select) time and the median triangles along
// the path at the thesis's 1024×768. Rows "<prefix>error_px,select_median_ms,select_max_ms,triangles_median".
std::string roamSweep(LabRun& run, const LodConfig& config, const std::string& prefix,
                      const std::string& label, int step0, int steps) {
  const int frames = run.quick ? 10 : 60;
  const std::vector<float> taus =
      run.quick ? std::vector<float>{2, 8} : std::vector<float>{0.5f, 1, 2, 4, 8, 16, 32};
  const int w = 1024, h = 768;
  run.settings["frames"] = frames;
  run.settings["viewport"] = "1024x768";
  run.settings["taus"] = taus;
  std::string csv;
  auto method = orUsageError(makeLodMethod("roam"));
  if (auto st = method->build(*run.field, config); !st) throw UsageError(st.error().message);
  for (std::size_t k = 0; k < taus.size(); ++k) {
    run.progress.step(fmt::format("{}τ={}", label, taus[k]), step0 + int(k), steps);
    std::vector<double> ms, tris;
    DrawList list;
    for (int f = 0; f < frames; ++f) {
      const View view = View::fromCamera(labCamera(*run.field, f, frames), w, h);
      const auto t0 = std::chrono::steady_clock::now();
      method->select(view, taus[k], list);
      ms.push_back(msSince(t0));
      tris.push_back(double(list.triangles));
    }
    csv += fmt::format("{}{},{},{},{}\n", prefix, taus[k], num(labMedian(ms)), num(maxOf(ms)),
                       num(labMedian(tris)));
  }
  return csv;
}

void labGraph1(LabRun& run) {
  writeTextFile(run.path("graph1.csv"), "error_px,select_median_ms,select_max_ms,triangles_median\n" +
                                            roamSweep(run, LodConfig{}, "", "roam ", 0, run.quick ? 2 : 7));
}

std::string labGraph2Unavailable() {
  if (std::string why = labNeedsRoam(); !why.empty()) return why;
  LodConfig probe;
  if (!setRoamSegments(probe, 8)) return "this build's LodConfig has no roamSegments";
  return {};
}

void labGraph2(LabRun& run) {
  std::string csv = "segments,error_px,select_median_ms,select_max_ms,triangles_median\n";
  const int per = run.quick ? 2 : 7;
  for (int k = 0; k < 3; ++k) {
    const int segments = 8 << k;
    LodConfig config;
    setRoamSegments(config, segments);
    csv += roamSweep(run, config, fmt::format("{},", segments), fmt::format("{} segments ", segments),
                     k * per, 3 * per);
  }
  run.settings["segments"] = {8, 16, 32};
  writeTextFile(run.path("graph2.csv"), csv);
}

// ---- graph3: the thesis's method with its layout, FPS along the automatic camera ----
void labGraph3(LabRun& run) {
  gl::HeadlessContext& ctx = run.context();
  ctx.debug().reset();
  const int frames = run.quick ? 12 : 200;
  const auto [w, h] = run.quick ? std::pair{320, 240} : std::pair{1024, 768};
  MethodOptions m;
  m.method = "rings";
  m.ring_layout = "thesis";  // 6 levels of 32 steps, 39 552 triangles
  PreparedTerrain p = prepareTerrain(run.app, run.terrain, m, w, h);
  const ResolvedScene scene = resolveScene(run.app, {});
  gl::FrameSettings fs;
  const auto renderer = makeSceneRenderer(run.app, scene, p, w, h, fs);
  gl::RenderTarget target(w, h);
  run.settings = {{"frames", frames},
                  {"size", fmt::format("{}x{}", w, h)},
                  {"method", "rings"},
                  {"layout", "thesis (ringTriangles = 0)"},
                  {"renderer", ctx.info().renderer}};
  std::string csv = "frame,frame_ms,fps,select_ms,gpu_terrain_ms,triangles\n";
  DrawList list;
  for (int f = -1; f < frames; ++f) {  // one warm-up frame (shader compilation)
    run.progress.step("flight", std::max(f, 0), frames);
    fs.camera = flightCamera(*p.field, std::max(f, 0), frames);
    const FrameTimes t = renderFrame(*renderer, *p.method, p.error_px, fs, target, list);
    if (f < 0) continue;
    csv += fmt::format("{},{},{},{},{},{}\n", f, num(t.frame_ms), num(1000.0 / t.frame_ms), num(t.select_ms),
                       num(t.gpu_terrain_ms), list.triangles);
  }
  labCheckGl(ctx, "graph3");
  writeTextFile(run.path("frames.csv"), csv);
}

// ---- methods: every method at several τ along the same path, with images for the quality metrics ----
void labMethods(LabRun& run) {
  gl::HeadlessContext& ctx = run.context();
  ctx.debug().reset();
  const int frames = run.quick ? 4 : 24;
  const int pop_every = run.quick ? 2 : 4;  // a popping pair (the frame and one small step on) every n frames
  const int error_every = run.quick ? 4 : 6;
  const auto [w, h] = run.quick ? std::pair{160, 90} : std::pair{480, 270};
  const std::vector<float> taus = run.quick ? std::vector<float>{2} : std::vector<float>{1, 2, 4};
  std::vector<std::string> methods = lodMethodNames();
  if (std::find(methods.begin(), methods.end(), "reference") == methods.end())
    throw InternalError("the method registry has no 'reference' method");
  // The reference first: it is the image every other is held to.
  std::stable_partition(methods.begin(), methods.end(),
                        [](const std::string& n) { return n == "reference"; });
  struct Config {
    std::string method;
    float tau;
  };
  std::vector<Config> configs;
  for (const std::string& name : methods) {
    // τ changes nothing for the reference (every sample is a vertex) nor for the rings (their layout is fixed
    // at build, here by the triangle budget: held to a τ on a rough map they reach millions of triangles).
    if (name == "reference" || name == "rings")
      configs.push_back({name, 0.0f});
    else
      for (float tau : taus) configs.push_back({name, tau});
  }
  run.settings = {
      {"frames", frames},
      {"size", fmt::format("{}x{}", w, h)},
      {"taus", taus},
      {"methods", methods},
      {"pop_every", pop_every},
      {"pop_step", fmt::format("1/{} of the two laps", kPathSteps)},
      {"error_every", error_every},
      {"rings", fmt::format("built to the default triangle budget ({} triangles; LodConfig::ringTriangles)",
                            LodConfig{}.ringTriangles)},
      {"renderer", ctx.info().renderer}};
  const ResolvedScene scene = resolveScene(run.app, {});
  std::filesystem::create_directories(run.dir / "frames");
  std::string frames_csv =
      "method,error_px,frame,sub_step,image,select_ms,frame_ms,gpu_terrain_ms,triangles,vertices,"
      "measured_error_max_px,measured_error_mean_px\n";
  std::string summary_csv =
      "method,error_px,build_ms,mesh_bytes,gpu_bytes,select_median_ms,frame_median_ms,gpu_terrain_median_ms,"
      "triangles_median,measured_error_max_px,measured_error_mean_px\n";
  std::string failed_csv;
  // Every configuration is built and given its renderer first; then the frames go round them (frame f of
  // every configuration, then f + 1), so the machine's noise falls on all of them alike.
  struct Live {
    Config cf;
    std::string tag;
    float select_tau = 0, tau = 0;
    PreparedTerrain p;
    gl::FrameSettings fs;
    std::unique_ptr<gl::Renderer> renderer;
    DrawList list;
    std::vector<double> select_ms, frame_ms, gpu_ms, tris;
    double err_max = 0, err_sum = 0;
    int err_n = 0;
  };
  std::vector<std::unique_ptr<Live>> live;
  const int steps = int(configs.size()) + frames;
  gl::RenderTarget target(w, h);
  for (std::size_t c = 0; c < configs.size(); ++c) {
    const Config& cf = configs[c];
    auto l = std::make_unique<Live>();
    l->cf = cf;
    l->tag = cf.tau > 0 ? fmt::format("{}-{}", cf.method, cf.tau) : cf.method;
    run.progress.step(fmt::format("build {}{}", cf.method, cf.tau > 0 ? fmt::format(" τ={}", cf.tau) : ""),
                      int(c), steps);
    l->select_tau = cf.tau > 0 ? cf.tau : taus.front();
    // A method that cannot be built for this map (e.g. one needing (2^n+1)² samples) is reported in
    // failed.csv; the others still run.
    try {
      l->p = labPrepare(run, cf.method, l->select_tau);
    } catch (const UsageError& e) {
      failed_csv += fmt::format("{},{},\"{}\"\n", cf.method, cf.tau, e.what());
      continue;
    }
    // The τ the rings' budget achieved (for this viewport's projection) is what their row states.
    const auto* rings = dynamic_cast<const RingsLod*>(l->p.method.get());
    l->tau = rings ? rings->errorBoundPx(View::fromCamera(labCamera(*l->p.field, 0, frames), w, h)) : cf.tau;
    l->renderer = makeSceneRenderer(run.app, scene, l->p, w, h, l->fs);
    l->fs.camera = labCamera(*l->p.field, 0, frames);
    renderFrame(*l->renderer, *l->p.method, l->select_tau, l->fs, target, l->list);  // warm-up (shaders)
    live.push_back(std::move(l));
  }
  for (int f = 0; f < frames; ++f) {
    run.progress.step("frames", int(configs.size()) + f, steps);
    for (auto& lp : live) {
      Live& l = *lp;
      for (int sub = 0; sub <= (f % pop_every == 0 ? 1 : 0); ++sub) {
        l.fs.camera = labCamera(*l.p.field, f, frames, sub);
        const FrameTimes t = renderFrame(*l.renderer, *l.p.method, l.select_tau, l.fs, target, l.list);
        const std::string image = fmt::format("frames/{}-f{:03d}-s{}.png", l.tag, f, sub);
        writePngRgb(run.path(image), w, h, target.readRgb());
        std::string err_cols = ",";
        if (sub == 0 && f % error_every == 0) {
          const View view = View::fromCamera(l.fs.camera, w, h);
          TriangleMesh mesh;
          l.p.method->drawnTriangles(view, l.list, mesh);
          const ScreenErrorReport e = measureScreenSpaceError(*l.p.field, mesh, view, run.quick ? 4 : 2);
          l.err_max = std::max(l.err_max, e.maxErrorPx);
          l.err_sum += e.meanErrorPx;
          ++l.err_n;
          err_cols = fmt::format("{},{}", num(e.maxErrorPx), num(e.meanErrorPx));
        }
        frames_csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", l.cf.method, l.tau, f, sub, image,
                                  num(t.select_ms), num(t.frame_ms), num(t.gpu_terrain_ms), l.list.triangles,
                                  l.list.vertices, err_cols);
        if (sub == 0) {
          l.select_ms.push_back(t.select_ms);
          l.frame_ms.push_back(t.frame_ms);
          l.gpu_ms.push_back(t.gpu_terrain_ms);
          l.tris.push_back(double(l.list.triangles));
        }
      }
    }
  }
  for (const auto& lp : live) {
    const Live& l = *lp;
    summary_csv +=
        fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", l.cf.method, l.tau, num(l.p.build_ms),
                    l.p.method->stats().meshBytes, l.renderer->gpuBytes(), num(labMedian(l.select_ms)),
                    num(labMedian(l.frame_ms)), num(labMedian(l.gpu_ms)), num(labMedian(l.tris)),
                    num(l.err_max), num(l.err_n ? l.err_sum / l.err_n : 0.0));
  }
  labCheckGl(ctx, "methods");
  writeTextFile(run.path("frames.csv"), frames_csv);
  writeTextFile(run.path("summary.csv"), summary_csv);
  if (!failed_csv.empty()) writeTextFile(run.path("failed.csv"), "method,error_px,error\n" + failed_csv);
}

// ---- scaling: build, memory and per-frame selection against the map's size, CPU only ----
void labScaling(LabRun& run) {
  const std::vector<int> sizes =
      run.quick ? std::vector<int>{65, 129, 257} : std::vector<int>{513, 1025, 2049, 4097, 8193};
  const int frames = run.quick ? 8 : 30;
  const float tau = 2.0f;
  const int w = 1024, h = 768;
  // A (method, size) is skipped when the previous size's build, scaled by the samples' ratio, would pass
  // these: the lab's 10 minutes and this machine's memory.
  const double max_build_ms = 60000, max_bytes = 2e9;
  const std::vector<std::string> methods = lodMethodNames();
  run.settings = {{"sizes", sizes},
                  {"frames", frames},
                  {"error_px", tau},
                  {"viewport", "1024x768"},
                  {"max_build_ms", max_build_ms},
                  {"max_bytes", max_bytes},
                  {"source", "the lab's terrain, resampled bilinearly"},
                  {"build", "the fastest of 3 builds up to 1025², 1 above"}};
  std::string csv = "method,size,samples,build_ms,mesh_bytes,select_median_ms,triangles_median,skipped\n";
  struct Last {
    double samples = 0, build_ms = 0, bytes = 0;
  };
  std::vector<Last> last(methods.size());
  const int steps = int(sizes.size() * methods.size());
  for (std::size_t s = 0; s < sizes.size(); ++s) {
    const Heightfield field = resampledHeightfield(*run.field, sizes[s]);
    const double samples = double(field.sampleCount());
    for (std::size_t m = 0; m < methods.size(); ++m) {
      run.progress.step(fmt::format("{}² {}", sizes[s], methods[m]), int(s * methods.size() + m), steps);
      if (last[m].samples > 0) {
        const double grow = samples / last[m].samples;
        if (last[m].build_ms * grow > max_build_ms || last[m].bytes * grow > max_bytes) {
          csv += fmt::format("{},{},{},,,,,estimated {:.0f} ms build and {:.0f} MB\n", methods[m], sizes[s],
                             samples, last[m].build_ms * grow, last[m].bytes * grow / 1e6);
          last[m] = {samples, last[m].build_ms * grow, last[m].bytes * grow};
          continue;
        }
      }
      // The fastest of a few builds (the machine is shared); one at the large sizes.
      std::unique_ptr<LodMethod> method;
      std::string build_error;
      double build_ms = 1e300;
      for (int b = 0; b < (run.quick || sizes[s] > 1025 ? 1 : 3); ++b) {
        method = orUsageError(makeLodMethod(methods[m]));
        const auto t0 = std::chrono::steady_clock::now();
        if (auto st = method->build(field, LodConfig{}); !st) {
          build_error = st.error().message;
          break;
        }
        build_ms = std::min(build_ms, msSince(t0));
      }
      if (!build_error.empty()) {  // this method cannot take this map; the others go on
        csv += fmt::format("{},{},{},,,,,\"{}\"\n", methods[m], sizes[s], samples, build_error);
        continue;
      }
      std::vector<double> ms, tris;
      DrawList list;
      for (int f = 0; f < frames; ++f) {
        const View view = View::fromCamera(flightCamera(field, f, frames), w, h);
        const auto t1 = std::chrono::steady_clock::now();
        method->select(view, tau, list);
        ms.push_back(msSince(t1));
        tris.push_back(double(list.triangles));
      }
      const double bytes = double(method->stats().meshBytes);
      csv += fmt::format("{},{},{},{},{},{},{},\n", methods[m], sizes[s], samples, num(build_ms), bytes,
                         num(labMedian(ms)), num(labMedian(tris)));
      last[m] = {samples, build_ms, bytes};
    }
  }
  writeTextFile(run.path("scaling.csv"), csv);
}

}  // namespace krajina::app
