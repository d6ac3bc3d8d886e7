// The thesis's skydome (CreateDome) and its vertex colouring (CalculateColors, eq. 15); thesis §3.2.3, §4.4.
#include "krajina/core/skydome.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <glm/geometric.hpp>

#include "krajina/core/sun.h"

namespace krajina {

int skydomeVertexCount(int detail, int rings) {
  return rings * detail + 1;
}

int skydomeTriangleCount(int detail, int rings) {
  return detail * (2 * rings - 1);
}

SkyMesh buildSkydome(int detail, int rings) {
  assert(detail >= 3 && rings >= 1);
  SkyMesh mesh;
  mesh.positions.reserve(std::size_t(skydomeVertexCount(detail, rings)));
  for (int r = 0; r < rings; ++r) {
    const double elevation_deg = 90.0 * double(r) / double(rings);
    for (int i = 0; i < detail; ++i) {
      mesh.positions.push_back(directionFromAngles(360.0 * double(i) / double(detail), elevation_deg));
    }
  }
  mesh.positions.emplace_back(0.0f, 1.0f, 0.0f);

  const auto vertex = [detail](int r, int i) {
    return std::uint32_t(r * detail + i % detail);
  };
  const std::uint32_t apex = std::uint32_t(rings * detail);
  mesh.indices.reserve(std::size_t(3 * skydomeTriangleCount(detail, rings)));
  for (int r = 0; r + 1 < rings; ++r) {
    for (int i = 0; i < detail; ++i) {
      // Azimuth grows to the right when looking outwards, so lower-left, lower-right, upper-right is
      // counter-clockwise seen from the centre.
      mesh.indices.insert(mesh.indices.end(), {vertex(r, i), vertex(r, i + 1), vertex(r + 1, i + 1)});
      mesh.indices.insert(mesh.indices.end(), {vertex(r, i), vertex(r + 1, i + 1), vertex(r + 1, i)});
    }
  }
  for (int i = 0; i < detail; ++i) {
    mesh.indices.insert(mesh.indices.end(), {vertex(rings - 1, i), vertex(rings - 1, i + 1), apex});
  }
  return mesh;
}

SkyMesh buildSkybox() {
  SkyMesh mesh;
  for (std::uint32_t v = 0; v < 8; ++v) {
    mesh.positions.emplace_back((v & 1u) ? 1.0f : -1.0f, (v & 2u) ? 1.0f : -1.0f, (v & 4u) ? 1.0f : -1.0f);
  }
  // Face with outward normal n = sign·e_axis: corners c ± u ± w in the order (−u−w), (+u−w), (+u+w), (−u+w),
  // whose normal (2u)×(2u+2w) = 4·u×w must be −n (towards the centre). With u = e_(axis+1), w = e_(axis+2)
  // (cyclic) u×w = e_axis, right for sign −1; for sign +1 swap u and w.
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      int u = (axis + 1) % 3, w = (axis + 2) % 3;
      if (sign > 0) std::swap(u, w);
      const auto corner = [&](int su, int sw) {
        std::uint32_t v = sign > 0 ? (1u << axis) : 0u;
        if (su > 0) v |= 1u << u;
        if (sw > 0) v |= 1u << w;
        return v;
      };
      const std::uint32_t a = corner(-1, -1), b = corner(1, -1), c = corner(1, 1), d = corner(-1, 1);
      mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
    }
  }
  return mesh;
}

float rec709Luminance(const glm::vec3& c) {
  return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
}

ThesisSkyColors thesisSkyColors(const glm::vec3& light_ambient, const glm::vec3& att_color) {
  ThesisSkyColors colors;
  colors.sky_color = light_ambient * att_color;
  colors.far_color =
      rec709Luminance(colors.sky_color) > rec709Luminance(light_ambient) ? colors.sky_color : light_ambient;
  return colors;
}

namespace {

glm::vec3 colorFor(const glm::vec3& n, const glm::vec3& d, const glm::vec3& light_ambient,
                   const ThesisSkyColors& colors, const ThesisSkyParams& params) {
  const float height = std::clamp(n.y, 0.0f, 1.0f);
  const float n_dot_d = glm::dot(n, d);
  const glm::vec3 haze = (1.0f - height) * colors.far_color;
  const glm::vec3 zenith = height * colors.sky_color;
  if (params.variant == ThesisSkyVariant::HeightOnly) return haze + zenith;
  if (params.sun_term == ThesisSunTerm::Multiply) {
    const glm::vec3 sun = std::max(n_dot_d, params.sun_floor) * light_ambient;
    return params.variant == ThesisSkyVariant::SunOnHaze ? haze * sun + zenith : (haze + zenith) * sun;
  }
  const glm::vec3 sun = std::max(n_dot_d, 0.0f) * light_ambient;
  return params.variant == ThesisSkyVariant::SunOnHaze ? (1.0f - height) * (colors.far_color + sun) + zenith
                                                       : haze + zenith + sun;
}

}  // namespace

glm::vec3 thesisSkyColor(const glm::vec3& direction, const glm::vec3& light_direction,
                         const glm::vec3& light_ambient, const ThesisSkyParams& params) {
  return colorFor(glm::normalize(direction), glm::normalize(light_direction), light_ambient,
                  thesisSkyColors(light_ambient, params.att_color), params);
}

void colorSkyVertices(std::span<const glm::vec3> positions, const glm::vec3& light_direction,
                      const glm::vec3& light_ambient, const ThesisSkyParams& params,
                      std::span<glm::vec3> out) {
  assert(out.size() == positions.size());
  const ThesisSkyColors colors = thesisSkyColors(light_ambient, params.att_color);
  const glm::vec3 d = glm::normalize(light_direction);
  for (std::size_t k = 0; k < positions.size(); ++k) {
    out[k] = colorFor(glm::normalize(positions[k]), d, light_ambient, colors, params);
  }
}

}  // namespace krajina
