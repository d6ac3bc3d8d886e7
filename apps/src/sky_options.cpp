#include "sky_options.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <span>
#include <vector>

namespace krajina::app {
namespace {

CLI::Validator oneOf(std::span<const std::string_view> names) {
  return CLI::IsMember(std::vector<std::string>(names.begin(), names.end()));
}

// --shadows, in gl::TerrainShadows's order.
constexpr std::array<std::string_view, 3> kTerrainShadowNames{"exact", "map", "off"};

}  // namespace

void addSkyOptions(CLI::App& cmd, SkyOptions& opt, const std::string& model_flag) {
  cmd.add_option(model_flag, opt.model, "Sky model: gradient, thesis1, thesis2, thesis3, physical")
      ->check(oneOf(skyModelNames()));
  cmd.add_option("--sky-tier", opt.tier,
                 "How the sky is drawn: auto, vertex (dome), pixel, box (vertex-coloured skybox), cubemap")
      ->check(oneOf(skyTierNames()));
  cmd.add_option("--sun-shape", opt.sun_shape, "Sun: quad (textured sprite), disc, sphere, none")
      ->check(oneOf(sunShapeNames()));
  cmd.add_option("--sun-size", opt.sun_size_deg, "Drawn sun's angular diameter in degrees (real: 0.533)")
      ->check(finiteRange(1e-3, 30));
  cmd.add_option("--exposure", opt.exposure, "Exposure before the tone curve")->check(finiteRange(1e-6, 1e6));
  cmd.add_flag("--fixed-exposure", opt.fixed_exposure,
               "Physical sky: do not adjust the exposure to the sun (--exposure alone)");
  cmd.add_flag("--no-aerial", opt.no_aerial, "Physical sky: no aerial perspective over the terrain");
}

gl::SkySettings resolveSky(const AppContext& app, const SkyOptions& opt) {
  const Settings::Sky& s = app.settings.sky;
  gl::SkySettings out;
  // The settings file's values were checked when it was read, the command line's by CLI11.
  out.model = parseSkyModel(opt.model.value_or(s.model)).value_or(SkyModel::Physical);
  out.tier = parseSkyTier(opt.tier.value_or(s.tier)).value_or(SkyTier::Auto);
  out.sunShape = parseSunShape(opt.sun_shape.value_or(s.sun_shape)).value_or(SunShape::Quad);
  out.sunSize_deg = opt.sun_size_deg.value_or(s.sun_size_deg);
  out.exposure = opt.exposure.value_or(s.exposure);
  out.autoExposure = s.auto_exposure && !opt.fixed_exposure;
  out.aerialPerspective = s.aerial_perspective && !opt.no_aerial;
  return out;
}

void addLightingOptions(CLI::App& cmd, LightingOptions& opt) {
  cmd.add_option("--shadows", opt.shadows,
                 "Terrain shadows: exact (CPU running-maximum sweep, soft), map (GPU shadow map), off")
      ->check(oneOf(kTerrainShadowNames))
      ->default_val(std::string(kTerrainShadowNames[0]));
  cmd.add_flag("--no-ao", opt.no_ao, "No ambient occlusion (sky visibility) on the sky light");
}

gl::TerrainShadows terrainShadows(const LightingOptions& opt) {
  const auto named = std::find(kTerrainShadowNames.begin(), kTerrainShadowNames.end(), opt.shadows);
  assert(named != kTerrainShadowNames.end());  // the option's check
  return gl::TerrainShadows(named - kTerrainShadowNames.begin());
}

void applyLighting(const LightingOptions& opt, gl::FrameSettings& fs) {
  fs.terrainShadows = terrainShadows(opt);
  fs.ambientOcclusion = !opt.no_ao;
}

gl::RendererOptions rendererOptions(const AppContext& app, bool ambient_occlusion) {
  gl::RendererOptions o;
  o.ambientOcclusion = ambient_occlusion;
  o.skyDetail = app.settings.sky.detail;
  o.skyRings = app.settings.sky.rings;
  return o;
}

}  // namespace krajina::app
