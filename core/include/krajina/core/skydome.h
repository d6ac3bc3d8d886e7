// The thesis's sky: the skydome and skybox meshes and the vertex colouring of its eq. (15) in the three
// variants its Figure 4.1 compares (SPEC.md §2; thesis §3.2.3 "Zobrazování oblohy a slunce", §4.4).
//
// Both meshes are plain data for a camera at the centre: positions in the world frame of sun.h (x east,
// y up, z south, so north is −z), triangles counter-clockwise seen from the centre (so back-face culling
// with the usual GL_CCW front face keeps them). The renderer scales them or draws them at infinite depth.
//
// Sections: [Meshes] [Thesis colouring]
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

namespace krajina {

// ---------------------------------------------------------------------------------------------------------
// [Meshes]
// ---------------------------------------------------------------------------------------------------------
struct SkyMesh {
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> indices;  // triangle list, 3 per triangle
};

// The skydome of SPEC §2 and the thesis's CreateDome(): `rings` rings of `detail` vertices, ring r at
// elevation r·90°/rings (r = 0 .. rings−1, so 0° up to one step below 90°), vertex i of a ring at azimuth
// i·360°/detail from north eastward (directionFromAngles in sun.h); the ring closes by index, so there is
// no duplicate seam vertex. Then one apex vertex at +y. Positions are unit vectors (the dome's directions).
//   vertex index: ring r, segment i → r·detail + i; apex → rings·detail
//   vertices:  rings·detail + 1
//   triangles: 2·detail·(rings − 1) quads' halves + detail in the apex fan = detail·(2·rings − 1)
// Each quad (r, i)–(r, i+1)–(r+1, i+1)–(r+1, i) gives (r,i)(r,i+1)(r+1,i+1) and (r,i)(r+1,i+1)(r+1,i); the
// fan gives (top,i)(top,i+1)(apex). Preconditions: detail >= 3, rings >= 1 (settings.h checks both).
SkyMesh buildSkydome(int detail, int rings);
int skydomeVertexCount(int detail, int rings);
int skydomeTriangleCount(int detail, int rings);

// A cube with corners at ±1 (8 vertices, 12 triangles, inward-facing). Vertex v has x = +1 when bit 0 of v
// is set, y = +1 for bit 1, z = +1 for bit 2. A textured skybox samples a cube map with the interpolated
// position (the direction), so 8 shared vertices suffice; a vertex-coloured one uses thesisSkyColor on the
// normalised corners (only 8 colours: the thesis's reason for preferring the dome).
SkyMesh buildSkybox();

// ---------------------------------------------------------------------------------------------------------
// [Thesis colouring] eq. (15)
// ---------------------------------------------------------------------------------------------------------
// The thesis (CalculateColors) defines, from the light's ambient colour LightAmbiColor:
//   SkyColor (zenith)  = LightAmbiColor · AttColor, per component (AttColor: the sky's blue tint)
//   FarColor (horizon) = the lighter of LightAmbiColor and SkyColor — "lighter" is taken here as the larger
//                        Rec. 709 luminance (0.2126 R + 0.7152 G + 0.0722 B), ties to LightAmbiColor — so
//                        evening horizons do not go black;
// and per vertex, with N the unit direction of the vertex, D the unit direction towards the light and
//   Height = clamp(N.y, 0, 1)  (the vertex's height on the unit dome, i.e. sin(elevation); the thesis
//                               computes the FarColor/SkyColor ratio "from the height of the vertex"),
//   OutColor = ((1 − Height)·FarColor + Height·SkyColor) · (N·D) · LightAmbiColor          (15)
// The thesis gives no clamp for N·D, which is negative on the anti-sun half; eq. (15) taken literally would
// paint that half black (or negative). krajina uses s = max(N·D, sun_floor) in place of N·D.
//
// The three variants of Figure 4.1, with base = (1 − Height)·FarColor + Height·SkyColor:
//   HeightOnly (1): base                                           — haze by height alone
//   SunOnHaze  (2): (1 − Height)·FarColor·s·LightAmbiColor + Height·SkyColor — the sun term on the haze only
//   SunOnDome  (3): base·s·LightAmbiColor                          — eq. (15), the thesis's final choice
//
// The equation as extracted from the thesis lost its '+' signs and parentheses, so a second reading fits
// the text too ("the result is used to brighten the areas near the sun"): the sun term added, not
// multiplied. ThesisSunTerm::Add gives it, with s = max(N·D, 0):
//   SunOnHaze: (1 − Height)·(FarColor + s·LightAmbiColor) + Height·SkyColor;  SunOnDome: base +
//   s·LightAmbiColor
// Multiply (SPEC §2's reading) is the default.
//
// Units: whatever the light colour is in (krajina's relative linear RGB, 1 = the full noon sun); the result
// is not clamped.
enum class ThesisSkyVariant { HeightOnly = 1, SunOnHaze = 2, SunOnDome = 3 };
enum class ThesisSunTerm { Multiply, Add };

struct ThesisSkyParams {
  ThesisSkyVariant variant = ThesisSkyVariant::SunOnDome;
  // The thesis does not list its AttColor; this blue tint is krajina's choice. With every component <= 1
  // the zenith is never lighter than the ambient colour, so FarColor is the ambient colour; components > 1
  // make the "lighter" rule matter.
  glm::vec3 att_color{0.35f, 0.60f, 1.00f};
  ThesisSunTerm sun_term = ThesisSunTerm::Multiply;
  float sun_floor = 0.25f;  // Multiply only: s = max(N·D, sun_floor), so the anti-sun side keeps a quarter
  // The renderer's LightAmbiColor: the ambient component of the light, as a fraction of the day cycle's sun
  // colour (the thesis does not list its light's ambient; with the whole sun colour the haze is white).
  float ambient_fraction = 0.6f;
};

struct ThesisSkyColors {
  glm::vec3 far_color{0.0f};  // FarColor, at the horizon
  glm::vec3 sky_color{0.0f};  // SkyColor, at the zenith
};

float rec709Luminance(const glm::vec3& linear_rgb);
ThesisSkyColors thesisSkyColors(const glm::vec3& light_ambient, const glm::vec3& att_color);

// One direction (need not be unit; normalised here, must not be zero). light_direction: towards the light,
// must not be zero.
glm::vec3 thesisSkyColor(const glm::vec3& direction, const glm::vec3& light_direction,
                         const glm::vec3& light_ambient, const ThesisSkyParams& params);

// Per-vertex colours of a sky mesh (the thesis recomputes them whenever the light changes; ~6 ns a vertex).
// Precondition: out.size() == positions.size().
void colorSkyVertices(std::span<const glm::vec3> positions, const glm::vec3& light_direction,
                      const glm::vec3& light_ambient, const ThesisSkyParams& params,
                      std::span<glm::vec3> out);

}  // namespace krajina
