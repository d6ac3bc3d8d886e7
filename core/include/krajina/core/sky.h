// The sky's choices, shared by the settings, the command line, the renderer and the viewer: which model
// colours the sky, which tier draws it, how the sun is drawn; and the sun's sprite, the procedural texture
// of the thesis's camera-facing sun quad.
//
// Models (SPEC §2; issue #5):
//   gradient   the foundation's zenith-to-horizon gradient (sky_gradient.h)
//   thesis1    the thesis's dome colouring, height only                  (skydome.h, ThesisSkyVariant)
//   thesis2    the thesis's dome colouring, the sun angle on the haze
//   thesis3    the thesis's dome colouring, the sun angle over the dome  (eq. 15, the thesis's choice)
//   physical   Hillaire 2020 with Rayleigh, Mie and ozone, multiple scattering and aerial perspective
//              (atmosphere.h); the sun's light from the transmittance
// Tiers (how the sky is drawn):
//   vertex     colour per skydome vertex (the thesis's way, and the cheap tier: a few thousand evaluations)
//   pixel      colour per pixel (the sky-view LUT sampled per pixel for the physical model)
//   box        the thesis's vertex-coloured skybox: a cube with a colour per corner (8 colours, which is why
//              the thesis preferred the dome)
//   cubemap    a textured skybox: the model rendered into a 6×128² cube map per texel whenever the sky is
//              updated, sampled per pixel on a cube
//   auto       vertex on a software renderer (llvmpipe, softpipe, SwiftShader), pixel otherwise
//
// Sections: [Choices] [Exposure] [Sun sprite]
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace krajina {

// ---------------------------------------------------------------------------------------------------------
// [Choices] Names are the lower-case words above; parse* returns nullopt for anything else.
// ---------------------------------------------------------------------------------------------------------
enum class SkyModel { Gradient, Thesis1, Thesis2, Thesis3, Physical };
enum class SkyTier { Auto, Vertex, Pixel, Box, Cubemap };
// Quad: the thesis's camera-facing sprite; Disc: an analytic disc; Sphere: a sphere mesh along the light
// direction, limb-darkened by its normal; None: no sun drawn (the sky's glow around it stays).
enum class SunShape { Quad, Disc, Sphere, None };

std::string_view skyModelName(SkyModel model);
std::string_view skyTierName(SkyTier tier);
std::string_view sunShapeName(SunShape shape);
std::optional<SkyModel> parseSkyModel(std::string_view name);
std::optional<SkyTier> parseSkyTier(std::string_view name);
std::optional<SunShape> parseSunShape(std::string_view name);
// All names, in enum order (for help texts, messages and the viewer's lists).
std::span<const std::string_view> skyModelNames();
std::span<const std::string_view> skyTierNames();
std::span<const std::string_view> sunShapeNames();

bool isThesisSky(SkyModel model);

// True for the GL_RENDERER strings of renderers that rasterise on the CPU: Mesa's llvmpipe and softpipe,
// SwiftShader, Microsoft's "GDI Generic" / "Software Rasterizer" (case-insensitive substring match).
bool isSoftwareRenderer(std::string_view gl_renderer);
// Auto → Vertex on a software renderer, Pixel otherwise; Vertex and Pixel stay.
SkyTier resolveSkyTier(SkyTier requested, std::string_view gl_renderer);

// ---------------------------------------------------------------------------------------------------------
// [Exposure]
// ---------------------------------------------------------------------------------------------------------
// An exposure for the physical sky that follows the day (a camera's rule of thumb, not a metering of the
// image): from the sun's illuminance on level ground E = luminance(sun_color)·max(sin e, 0) (sun_color the
// transmitted sunlight, ≤ 1), exposure = clamp((0.75 / (E + 0.05))^0.6, 0.5, 5): ~1.1 at a 50° sun, ~2.4 at
// 14°, ~5 at sunset and at night. The compression (0.6) keeps a low sun looking low instead of metering it up
// to noon's brightness.
double autoExposure(const glm::vec3& sun_color, double sun_elevation_sin);

// ---------------------------------------------------------------------------------------------------------
// [Sun sprite] The thesis draws the sun as a camera-facing quad with a transparent texture. krajina makes the
// texture: `size`² RGBA8, premultiplied alpha, radially symmetric about the centre. With ρ the distance from
// the centre in units of the quad's half-width and ρ_d = disc_fraction the disc's radius:
//   disc (ρ <= ρ_d): opaque, limb-darkened I = 1 − 0.6·(1 − sqrt(1 − (ρ/ρ_d)²)) (the sun's visible limb
//                    darkening, Eddington's linear law with u = 0.6), antialiased over one texel;
//   glow (ρ > ρ_d):  alpha = 0.35·(ρ_d / ρ)³ faded to 0 at ρ = 1, colour = alpha (premultiplied white).
// Row 0 is the top. Preconditions: size >= 4, 0 < disc_fraction < 1.
// ---------------------------------------------------------------------------------------------------------
std::vector<std::uint8_t> makeSunSprite(int size, float disc_fraction);
constexpr float kSunSpriteDiscFraction = 0.25f;  // the disc is a quarter of the quad, the rest is glow

}  // namespace krajina
