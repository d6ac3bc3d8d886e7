// The foundation's sky: a zenith-to-horizon gradient whose colours, the sun's colour and the ambient light
// follow the sun's elevation (day blue, warm horizon at low sun, dark at night). It is the CPU side of the
// gradient the sky shader draws and the colour distance fog fades into; the thesis's dome colourings and the
// physically based sky (SPEC §2) replace it per setting.
//
// Units: relative linear RGB (1 = a white surface fully lit by the noon sun), before exposure.
#pragma once

#include <glm/vec3.hpp>

namespace krajina {

struct SkyGradient {
  glm::vec3 zenith{0.0f};
  glm::vec3 horizon{0.0f};
  glm::vec3 sunColor{0.0f};  // direct sunlight reaching the terrain
  glm::vec3 ambient{0.0f};   // light from the sky hemisphere
};

// sun_direction: unit vector towards the sun (y up).
SkyGradient skyGradientForSun(const glm::vec3& sun_direction);

}  // namespace krajina
