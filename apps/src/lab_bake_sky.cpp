// The lab's preprocessing and sky experiments (lab.h): table3, sky, fig41.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "bake_bench.h"
#include "krajina/core/atmosphere.h"
#include "krajina/core/first_view.h"
#include "krajina/core/lod.h"
#include "krajina/core/sun.h"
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

// The thesis's Table 3 (ms on 1025²): machine 1 (Pentium 4-M 2.2 GHz), 2 (Pentium D 915), 3 (E5200).
struct ThesisTable3Row {
  const char* prefix;  // the lab's map names that start with this compare with the row
  int m1, m2, m3;
};
constexpr ThesisTable3Row kThesisTable3[] = {
    {"error map", 20349, 14549, 10282},
    {"light map", 248, 172, 127},
    {"normal map", 1423, 1187, 351},
    {"shadow height (", 549, 329, 184},  // the thesis's "ShadowVolume-mapa"; not the soft-shadow rows
};
const ThesisTable3Row* thesisRow(const std::string& map) {
  for (const auto& r : kThesisTable3)
    if (map.rfind(r.prefix, 0) == 0) return &r;
  return nullptr;
}

}  // namespace

// ---- table3: the bakes against a memcpy of their bytes, and ROAM's error map when it exists ----
void labTable3(LabRun& run) {
  const int reps = run.quick ? 3 : 11;
  const SunState sun = resolveSun(run.app, {}).state;
  const bool thesis_size = run.field->width() == 1025 && run.field->height() == 1025;
  run.settings = {{"repetitions", reps},
                  {"size", fmt::format("{}x{}", run.field->width(), run.field->height())},
                  {"sun_azimuth_deg", sun.azimuth_deg},
                  {"sun_elevation_deg", sun.elevation_deg},
                  {"thesis_comparable", thesis_size}};
  run.progress.step("bakes", 0, 2);
  std::vector<BakeTiming> rows = measureBakeTimings(*run.field, reps, sun);
  run.progress.step("error map", 1, 2);
  std::string note;
  if (const std::string why = labNeedsRoam(); why.empty()) {
    // ROAM's preprocessing is its build: the error (variance) map.
    std::vector<double> ms;
    std::size_t bytes = 0;
    for (int r = 0; r < std::max(1, reps / 3); ++r) {
      auto roam = orUsageError(makeLodMethod("roam"));
      const auto t0 = std::chrono::steady_clock::now();
      if (auto st = roam->build(*run.field, LodConfig{}); !st) throw UsageError(st.error().message);
      ms.push_back(msSince(t0));
      bytes = roam->stats().meshBytes;
    }
    rows.push_back({"error map (roam build)", bytes, labMedian(ms), 0.0, 0.0});
  } else {
    note = "not available: " + why;
  }
  std::string csv =
      "map,bytes,median_ms,memcpy_ms,ratio_to_memcpy,thesis_m1_ms,thesis_m2_ms,thesis_e5200_ms,note\n";
  for (const BakeTiming& r : rows) {
    const ThesisTable3Row* t = thesis_size ? thesisRow(r.map) : nullptr;
    csv += fmt::format("\"{}\",{},{},{},{},{},{},{},\n", r.map, r.bytes, num(r.median_ms), num(r.memcpy_ms),
                       r.memcpy_ms > 0 ? num(r.median_ms / r.memcpy_ms) : std::string(),
                       t ? std::to_string(t->m1) : "", t ? std::to_string(t->m2) : "",
                       t ? std::to_string(t->m3) : "");
  }
  if (!note.empty()) {
    const ThesisTable3Row* t = thesis_size ? thesisRow("error map") : nullptr;
    csv += fmt::format("error map,,,,,{},{},{},{}\n", t ? std::to_string(t->m1) : "",
                       t ? std::to_string(t->m2) : "", t ? std::to_string(t->m3) : "", note);
  }
  writeTextFile(run.path("table3.csv"), csv);
}

// ---- sky: each model and tier's cost in a frame, and its picture against the physical CPU reference ----
void labSky(LabRun& run) {
  gl::HeadlessContext& ctx = run.context();
  ctx.debug().reset();
  const int frames = run.quick ? 3 : 25;
  const auto [w, h] = run.quick ? std::pair{160, 90} : std::pair{640, 360};
  const int dw = 96, dh = 54;  // the difference image (the CPU reference integrates every pixel)
  const double sun_az = 135.0, sun_el = 20.0;
  struct Row {
    SkyModel model;
    SkyTier tier;
    bool draw;
  };
  const std::vector<Row> rows = {
      {SkyModel::Gradient, SkyTier::Vertex, false}, {SkyModel::Gradient, SkyTier::Vertex, true},
      {SkyModel::Gradient, SkyTier::Pixel, true},   {SkyModel::Thesis1, SkyTier::Vertex, true},
      {SkyModel::Thesis2, SkyTier::Vertex, true},   {SkyModel::Thesis3, SkyTier::Vertex, true},
      {SkyModel::Thesis3, SkyTier::Pixel, true},    {SkyModel::Thesis3, SkyTier::Box, true},
      {SkyModel::Physical, SkyTier::Vertex, true},  {SkyModel::Physical, SkyTier::Pixel, true},
      {SkyModel::Physical, SkyTier::Cubemap, true}};
  run.settings = {{"frames", frames},
                  {"size", fmt::format("{}x{}", w, h)},
                  {"difference_size", fmt::format("{}x{}", dw, dh)},
                  {"sun_azimuth_deg", sun_az},
                  {"sun_elevation_deg", sun_el},
                  {"sun_shape", "none (the sky alone)"},
                  {"renderer", ctx.info().renderer}};
  MethodOptions m;
  PreparedTerrain terrain = prepareTerrain(run.app, run.terrain, m, 1024, 768);
  std::vector<std::unique_ptr<gl::Renderer>> renderers;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    auto r = gl::Renderer::create(*terrain.field, *terrain.method, rendererOptions(run.app, false));
    if (!r) throw InternalError(r.error().message);
    renderers.push_back(std::move(*r));
  }
  Camera camera = defaultCamera(*terrain.field);
  camera.yaw_deg = sun_az + 35.0;  // towards the sun's side of the sky, the sun itself off the image
  camera.pitch_deg = 12.0;
  camera.fovY_deg = 60.0;
  auto settingsFor = [&](const Row& row, int frame, bool moving, int fw, int fh) {
    gl::FrameSettings fs;
    fs.camera = camera;
    fs.width_px = fw;
    fs.height_px = fh;
    fs.fogDensity_per_m = run.app.settings.fog.density.value_or(fogDensityForExtent(*terrain.field));
    fs.sky = resolveSky(run.app, {});
    fs.sky.model = row.model;
    fs.sky.tier = row.tier;
    fs.sky.sunShape = SunShape::None;
    fs.sky.autoExposure = false;
    fs.drawSky = row.draw;
    fs.sunDirection = directionFromAngles(sun_az, moving ? sun_el + 0.05 * double(frame + 2) : sun_el);
    fs.terrainShadows = gl::TerrainShadows::Off;
    return fs;
  };
  // Cost: frames with no terrain, the rows taking turns frame by frame (the machine's noise falls on all
  // alike); the cost is the median of the per-frame differences to the baseline that draws no sky.
  const DrawList nothing;
  std::vector<std::vector<std::vector<double>>> ms(2, std::vector<std::vector<double>>(rows.size()));
  {
    gl::RenderTarget target(w, h);
    const int steps = 2 * (frames + 1);
    for (int pass = 0; pass < 2; ++pass)
      for (int f = -1; f < frames; ++f) {
        run.progress.step(pass == 0 ? "cost, sun still" : "cost, sun moving", pass * (frames + 1) + f + 1,
                          steps + 1);
        for (std::size_t k = 0; k < rows.size(); ++k) {
          const gl::FrameSettings fs = settingsFor(rows[k], f, pass == 1, w, h);
          target.bind();
          glFinish();
          const auto t0 = std::chrono::steady_clock::now();
          renderers[k]->render(fs, nothing, false);
          glFinish();
          if (f >= 0) ms[std::size_t(pass)][k].push_back(msSince(t0));
        }
      }
  }
  // The pictures: the linear frame (before exposure) of each row, and the CPU reference of the physical
  // model (core/atmosphere.h, 64 segments per ray) in the same directions.
  run.progress.step("pictures", 0, 1);
  std::string csv = "model,tier,frame_ms_still,frame_ms_moving,cost_ms_still,cost_ms_moving,image\n";
  gl::RenderTarget small(dw, dh);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    std::string image;
    if (rows[k].draw) {
      const gl::FrameSettings fs = settingsFor(rows[k], 0, false, dw, dh);
      small.bind();
      renderers[k]->render(fs, nothing, false);
      glFinish();
      image = fmt::format("sky-{}-{}.pfm", skyModelName(rows[k].model), skyTierName(rows[k].tier));
      writePfm(run.path(image), dw, dh, 3, renderers[k]->readLinearRgb());
    }
    auto cost = [&](int pass) {
      std::vector<double> d;
      for (std::size_t f = 0; f < ms[std::size_t(pass)][k].size(); ++f)
        d.push_back(ms[std::size_t(pass)][k][f] - ms[std::size_t(pass)][0][f]);
      return labMedian(d);
    };
    csv += fmt::format("{},{},{},{},{},{},{}\n", rows[k].draw ? skyModelName(rows[k].model) : "none",
                       rows[k].draw ? skyTierName(rows[k].tier) : "-", num(labMedian(ms[0][k])),
                       num(labMedian(ms[1][k])), num(cost(0)), num(cost(1)), image);
  }
  labCheckGl(ctx, "sky");
  const Atmosphere atmosphere = buildAtmosphere();
  const glm::dvec3 sun_dir(directionFromAngles(sun_az, sun_el));
  std::vector<float> reference(std::size_t(dw) * std::size_t(dh) * 3);
  const double t = std::tan(0.5 * camera.fovY_deg * 3.14159265358979 / 180.0), aspect = double(dw) / dh;
  for (int j = 0; j < dh; ++j) {
    run.progress.step("physical CPU reference", j, dh);
    for (int i = 0; i < dw; ++i) {
      const double x = ((i + 0.5) / dw * 2.0 - 1.0) * t * aspect, y = (1.0 - (j + 0.5) / dh * 2.0) * t;
      const glm::dvec3 dir = glm::normalize(camera.forward() + x * camera.right() + y * camera.up());
      const glm::dvec3 l = skyRadiance(atmosphere, camera.position_m.y, dir, sun_dir);
      for (int c = 0; c < 3; ++c)
        reference[(std::size_t(j) * std::size_t(dw) + std::size_t(i)) * 3 + std::size_t(c)] = float(l[c]);
    }
  }
  writePfm(run.path("reference-cpu.pfm"), dw, dh, 3, reference);
  writeTextFile(run.path("sky.csv"), csv);
}

// ---- fig41: the thesis's three sky colourings over the terrain, one view ----
void labFig41(LabRun& run) {
  gl::HeadlessContext& ctx = run.context();
  ctx.debug().reset();
  const auto [w, h] = run.quick ? std::pair{160, 90} : std::pair{480, 270};
  SceneOptions so;
  so.sun.azimuth_deg = 290.0;  // the README's Figure 4.1 view
  so.sun.elevation_deg = 25.0;
  const ResolvedScene scene = resolveScene(run.app, so);
  PreparedTerrain p = prepareTerrain(run.app, run.terrain, MethodOptions{}, w, h);
  gl::FrameSettings fs;
  const auto renderer = makeSceneRenderer(run.app, scene, p, w, h, fs);
  run.settings = {{"size", fmt::format("{}x{}", w, h)},
                  {"sun_azimuth_deg", 290.0},
                  {"sun_elevation_deg", 25.0},
                  {"method", std::string(p.method->name())}};
  gl::RenderTarget target(w, h);
  std::string csv = "model,image,mean_r,mean_g,mean_b\n";
  const SkyModel models[] = {SkyModel::Thesis1, SkyModel::Thesis2, SkyModel::Thesis3};
  for (int k = 0; k < 3; ++k) {
    run.progress.step(std::string(skyModelName(models[k])), k, 3);
    fs.sky.model = models[k];
    fs.camera = defaultCamera(*p.field);
    DrawList list;
    p.method->select(View::fromCamera(fs.camera, w, h), p.error_px, list);
    target.bind();
    renderer->render(fs, list, true);
    const std::vector<std::uint8_t> rgb = target.readRgb();
    const std::string image = fmt::format("{}.png", skyModelName(models[k]));
    writePngRgb(run.path(image), w, h, rgb);
    double sum[3] = {0, 0, 0};
    for (std::size_t i = 0; i < rgb.size(); ++i) sum[i % 3] += rgb[i];
    const double n = double(rgb.size() / 3);
    csv += fmt::format("{},{},{},{},{}\n", skyModelName(models[k]), image, num(sum[0] / n), num(sum[1] / n),
                       num(sum[2] / n));
  }
  labCheckGl(ctx, "fig41");
  writeTextFile(run.path("fig41.csv"), csv);
}

}  // namespace krajina::app
