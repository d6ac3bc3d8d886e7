// `krajina sky`: the sky alone as an equirectangular panorama (usable as a skybox elsewhere), rendered by the
// GPU passes of gl/sky.h headless: .png after exposure and the tone curve, .pfm in linear display units
// (HDR).

#include <fmt/format.h>

#include "krajina/core/file_io.h"
#include "krajina/core/sun.h"
#include "krajina/gl/context.h"
#include "krajina/gl/sky.h"
#include "render_common.h"
#include "scene_options.h"

namespace krajina::app {
namespace {

struct SkyCommandOptions {
  SunSourceOptions sun;
  SkyOptions sky;
  std::string size = "1024x512";
  std::string output = "sky.png";
  double altitude_m = 0.0;
};

void runSky(AppContext& app, const SkyCommandOptions& o) {
  app.loadSettings();
  const auto [w, h] = parseSize(o.size, "--size");
  // 32 M pixels (8192×4096) in RGBA32F are 512 MB on the GPU and as much again on the host.
  if (std::int64_t(w) * h > std::int64_t(8192) * 4096)
    throw UsageError(fmt::format("--size {}x{}: at most 8192x4096 pixels (33.5 M)", w, h));
  const std::string extension = lowerExtension(o.output);
  const bool pfm = extension == ".pfm", png = extension == ".png";
  if (!pfm && !png) throw UsageError(fmt::format("-o {}: expected a .png or .pfm file name", o.output));
  checkOutput(o.output);
  const ResolvedSun sun = resolveSun(app, o.sun);

  auto ctx = gl::HeadlessContext::create();
  if (!ctx) throw InternalError(ctx.error().message);
  auto sky = gl::Sky::create(AtmosphereParams{}, app.settings.sky.detail, app.settings.sky.rings,
                             (*ctx)->info().renderer);
  if (!sky) throw InternalError(sky.error().message);
  gl::SkySettings settings = resolveSky(app, o.sky);
  settings.aerialPerspective = false;  // no terrain
  gl::SkyFrame frame;
  frame.sunDirection = sun.state.direction;
  // The thesis's sun brings its colour (its 12); the others leave the sky model its sunlight (FrameSettings).
  if (sun.source.model == SunModel::Thesis) frame.sunColor = sun.state.color;
  frame.viewerAltitude_m = o.altitude_m;
  const auto t0 = std::chrono::steady_clock::now();
  (*sky)->update(settings, frame);
  const std::vector<float> rgba = (*sky)->renderPanorama(w, h, pfm);
  const double render_ms = msSince(t0);
  if ((*ctx)->debug().errorCount() != 0)
    throw InternalError(
        fmt::format("{} OpenGL errors while rendering the sky", (*ctx)->debug().errorCount()));

  const std::size_t n = std::size_t(w) * std::size_t(h);
  if (pfm) {
    std::vector<float> rgb(n * 3);
    for (std::size_t k = 0; k < n; ++k)
      for (int c = 0; c < 3; ++c) rgb[k * 3 + std::size_t(c)] = rgba[k * 4 + std::size_t(c)];
    writePfm(o.output, w, h, 3, rgb);
  } else {
    std::vector<std::uint8_t> rgb(n * 3);
    for (std::size_t k = 0; k < n; ++k)
      for (int c = 0; c < 3; ++c)
        rgb[k * 3 + std::size_t(c)] =
            std::uint8_t(std::lround(std::clamp(rgba[k * 4 + std::size_t(c)], 0.0f, 1.0f) * 255.0f));
    writePngRgb(o.output, w, h, rgb);
  }
  if (!app.quiet)
    fmt::print("wrote {} ({}x{} equirectangular, sky {}, {} ms on {})\n", o.output, w, h,
               skyModelName(settings.model), std::lround(render_ms), (*ctx)->info().renderer);
}

}  // namespace

void registerSky(CLI::App& root, AppContext& app) {
  auto opt = std::make_shared<SkyCommandOptions>();
  CLI::App* cmd = root.add_subcommand(
      "sky", "Render the sky alone as an equirectangular panorama (.png, or .pfm for HDR)");
  addSunSourceOptions(*cmd, opt->sun);
  addSkyOptions(*cmd, opt->sky, "--model");
  cmd->add_option("--size", opt->size, "Panorama size WxH (2:1 for a full sphere)")->default_val("1024x512");
  cmd->add_option("-o,--output", opt->output, "Output .png (tone-mapped) or .pfm (linear, HDR)")
      ->default_val("sky.png");
  cmd->add_option("--altitude", opt->altitude_m,
                  "Viewer altitude above sea level in metres, up to 59 km (1 km below the atmosphere's top)")
      ->check(finiteRange(0, 59000));
  cmd->callback([&app, opt] { runSky(app, *opt); });
}

}  // namespace krajina::app
