#include "viewer_panel.h"

#include <imgui.h>

#include <span>
#include <utility>

namespace krajina::app {
namespace {

// A combo over an enum whose values are the indices of `names`.
template <typename Enum>
void enumCombo(const char* label, Enum& value, std::span<const std::string_view> names) {
  const int index = int(value);
  if (ImGui::BeginCombo(label, std::string(names[std::size_t(index)]).c_str())) {
    for (int k = 0; k < int(names.size()); ++k)
      if (ImGui::Selectable(std::string(names[std::size_t(k)]).c_str(), k == index)) value = Enum(k);
    ImGui::EndCombo();
  }
}

bool sliderDouble(const char* label, double& value, double lo, double hi, const char* format) {
  return ImGui::SliderScalar(label, ImGuiDataType_Double, &value, &lo, &hi, format);
}

// Model (with the thesis's colouring variants), tier, sun, fog and exposure.
void skySection(gl::SkySettings& sky, float& fog_density, SkyTier resolved_tier) {
  ImGui::Separator();
  enumCombo("sky", sky.model, skyModelNames());
  enumCombo("sky tier", sky.tier, skyTierNames());
  if (sky.tier == SkyTier::Auto) {
    ImGui::SameLine();
    ImGui::Text("(%s)", std::string(skyTierName(resolved_tier)).c_str());
  }
  if (isThesisSky(sky.model)) {
    bool add = sky.thesis.sun_term == ThesisSunTerm::Add;
    if (ImGui::Checkbox("eq. 15: sun term added", &add))
      sky.thesis.sun_term = add ? ThesisSunTerm::Add : ThesisSunTerm::Multiply;
    ImGui::ColorEdit3("AttColor", &sky.thesis.att_color.x);
  }
  if (sky.model == SkyModel::Physical) ImGui::Checkbox("aerial perspective", &sky.aerialPerspective);
  enumCombo("sun shape", sky.sunShape, sunShapeNames());
  float size = float(sky.sunSize_deg), exposure = float(sky.exposure);
  if (ImGui::SliderFloat("sun size", &size, 0.1f, 10.0f, "%.3f deg", ImGuiSliderFlags_Logarithmic))
    sky.sunSize_deg = size;
  ImGui::SliderFloat("fog density", &fog_density, 0.0f, 1e-3f, "%.2e /m", ImGuiSliderFlags_Logarithmic);
  if (ImGui::SliderFloat("exposure", &exposure, 0.05f, 20.0f, "%.2f", ImGuiSliderFlags_Logarithmic))
    sky.exposure = exposure;
}

// The day cycle: manual angles, or the thesis circle / SPA with the scene clock (and SPA's date and place).
void sunSection(SunSource& sun, const ViewerPanelStats& stats, ViewerPanelRequests& requests) {
  // In SunModel's order.
  int model = int(sun.model);
  if (ImGui::Combo("sun", &model, "manual\0thesis circle (12 colours)\0real sun (NREL SPA)\0"))
    sun.model = SunModel(model);
  if (sun.model == SunModel::Manual) {
    sliderDouble("sun azimuth", sun.azimuth_deg, 0.0, 360.0, "%.1f deg");
    sliderDouble("sun elevation", sun.elevation_deg, -20.0, 90.0, "%.1f deg");
    return;
  }
  float hours = float(stats.time_of_day_h), speed = float(stats.time_speed);
  if (ImGui::SliderFloat("time of day", &hours, 0.0f, 23.99f, "%.2f h")) requests.time_of_day_h = hours;
  if (ImGui::SliderFloat("speed", &speed, 0.0f, 10000.0f, "x%.0f", ImGuiSliderFlags_Logarithmic))
    requests.time_speed = speed;
  ImGui::Text("sun azimuth %.1f, elevation %.1f deg", sun.azimuth_deg, sun.elevation_deg);
  if (sun.model == SunModel::Spa) {
    ImGui::InputInt("year", &sun.time.year);
    ImGui::SliderInt("month", &sun.time.month, 1, 12);
    ImGui::SliderInt("day", &sun.time.day, 1, 31);
    sliderDouble("latitude", sun.latitude_deg, -90.0, 90.0, "%.3f deg");
    sliderDouble("longitude", sun.longitude_deg, -180.0, 180.0, "%.3f deg");
    sliderDouble("UTC offset", sun.time.utc_offset_h, -12.0, 14.0, "%.1f h");
  }
  if (!stats.sun_error.empty()) ImGui::TextWrapped("%s", std::string(stats.sun_error).c_str());
}

}  // namespace

ViewerPanel::ViewerPanel(std::vector<std::string> method_names, std::size_t method_index)
    : method_names_(std::move(method_names)), method_index_(method_index) {}

void ViewerPanel::recordFrame(double frame_s) {
  frame_times_ms_[frame_count_ % frame_times_ms_.size()] = float(frame_s * 1000.0);
  ++frame_count_;
}

void ViewerPanel::setMethod(std::size_t index, std::string status) {
  method_index_ = index;
  method_status_ = std::move(status);
}

ViewerPanelRequests ViewerPanel::draw(ViewerState& state, const ViewerPanelEdits& edits,
                                      const ViewerPanelStats& stats) {
  ViewerPanelRequests requests;
  if (!state.panel) return requests;
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::Begin("krajina", &state.panel, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::Text("%.1f fps  (%.2f ms)", stats.frame_s > 0 ? 1.0 / stats.frame_s : 0.0, stats.frame_s * 1000.0);
  ImGui::PlotLines("frame ms", frame_times_ms_.data(), int(frame_times_ms_.size()),
                   int(frame_count_ % frame_times_ms_.size()), nullptr, 0.0f, 100.0f, ImVec2(240, 60));
  ImGui::Text("%s", std::string(stats.gl_renderer).c_str());
  ImGui::Text("method %s: %llu triangles", method_names_[method_index_].c_str(),
              static_cast<unsigned long long>(stats.triangles));
  ImGui::Text("LOD select %.3f ms, GPU terrain %.2f ms, sky %.2f ms", stats.select_ms, stats.gpu.terrain_ms,
              stats.gpu.sky_ms);
  const Camera& cam = state.camera;
  ImGui::Text("camera %.1f, %.1f, %.1f m", cam.position_m.x, cam.position_m.y, cam.position_m.z);
  ImGui::Text("yaw %.1f  pitch %.1f  speed %.1f m/s", cam.yaw_deg, cam.pitch_deg, state.speed_mps);
  ImGui::Text("scene time %05.2f h (x%.0f)", stats.time_of_day_h, stats.time_speed);
  // The render scale: the frame's size relative to the window's, upscaled by the resolve.
  bool automatic = edits.render_scale.automatic();
  if (ImGui::Checkbox("auto render scale (15 fps)", &automatic)) {
    if (automatic)
      edits.render_scale.setAutomatic();
    else
      edits.render_scale.setFixed(edits.render_scale.scale());
  }
  float scale = float(edits.render_scale.scale());
  if (automatic)
    ImGui::Text("render scale %.2f", scale);
  else if (ImGui::SliderFloat("render scale", &scale, float(RenderScale::kMin), float(RenderScale::kMax),
                              "%.2f"))
    edits.render_scale.setFixed(scale);
  ImGui::Checkbox("walk (G)", &state.walk);
  ImGui::SameLine();
  ImGui::Checkbox("wireframe (F2)", &state.wireframe);
  if (ImGui::BeginCombo("LOD method", method_names_[method_index_].c_str())) {
    for (std::size_t k = 0; k < method_names_.size(); ++k)
      if (ImGui::Selectable(method_names_[k].c_str(), k == method_index_) && k != method_index_)
        requests.lod_method = k;
    ImGui::EndCombo();
  }
  if (!method_status_.empty()) ImGui::TextWrapped("%s", method_status_.c_str());
  ImGui::SliderFloat("error (px)", &edits.error_px, 0.25f, 16.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
  ImGui::Checkbox("colour by level (F3)", &state.color_by_level);
  ImGui::SameLine();
  ImGui::Checkbox("freeze LOD (F4)", &state.freeze_lod);
  ImGui::Separator();
  int shadows = int(state.shadows);  // in ViewerShadows's order
  if (ImGui::Combo("shadows", &shadows, "exact (CPU sweep)\0shadow map (GPU)\0off\0"))
    state.shadows = ViewerShadows(shadows);
  ImGui::Checkbox("ambient occlusion", &state.ambient_occlusion);
  int materials = int(state.materials);  // in kMaterialModeNames's order
  if (ImGui::Combo("materials", &materials,
                   "vertex colours\0colour texture\0colour + detail texture\0splatting\0"))
    state.materials = MaterialMode(materials);
  ImGui::Checkbox("light map (the thesis's)", &state.light_map);
  if (state.materials == MaterialMode::Splat) ImGui::Checkbox("splat cache", &state.splat_cache);
  sunSection(state.sun, stats, requests);
  skySection(edits.sky, edits.fog_density_per_m, stats.resolved_tier);
  ImGui::End();
  return requests;
}

}  // namespace krajina::app
