// The sky's command-line options (render, view, sky, bench), over the settings file's [sky] table.
#pragma once

#include <optional>
#include <string>

#include "app.h"
#include "krajina/gl/renderer.h"
#include "krajina/gl/sky.h"

namespace krajina::app {

struct SkyOptions {
  std::optional<std::string> model, tier, sun_shape;
  std::optional<double> sun_size_deg, exposure;
  bool no_aerial = false;
  bool fixed_exposure = false;
};
// model_flag: "--sky" (render, view, bench) or "--model" (the sky command).
void addSkyOptions(CLI::App& cmd, SkyOptions& opt, const std::string& model_flag = "--sky");
// Settings [sky], then the command line on top.
gl::SkySettings resolveSky(const AppContext& app, const SkyOptions& opt);
// Terrain shadows and ambient occlusion (render, view, bench flight).
struct LightingOptions {
  std::string shadows = "exact";  // exact (CPU sweep), map (GPU depth pass), off
  bool no_ao = false;
};
void addLightingOptions(CLI::App& cmd, LightingOptions& opt);
gl::TerrainShadows terrainShadows(const LightingOptions& opt);
void applyLighting(const LightingOptions& opt, gl::FrameSettings& fs);

// The renderer's construction options from the settings (the skydome's detail and rings).
// ambient_occlusion false: skip the sky-visibility bake (--no-ao).
gl::RendererOptions rendererOptions(const AppContext& app, bool ambient_occlusion = true);

}  // namespace krajina::app
