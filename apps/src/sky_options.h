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
// The renderer's construction options from the settings (the skydome's detail and rings).
gl::RendererOptions rendererOptions(const AppContext& app);

}  // namespace krajina::app
