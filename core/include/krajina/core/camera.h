// Camera, projection and frustum maths.
//
// World: metres, Y up, x east, z south (see heightfield.h). Yaw is a compass heading: 0° looks north (−z),
// 90° looks east (+x). Pitch is positive upwards.
//
// Rendering is camera-relative: the GPU gets positions minus the camera position, so the view matrix has no
// translation and a 16 km terrain does not jitter in float. The projection is reversed-Z with an infinite far
// plane and depth in [0, 1] (glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE), a float depth buffer, depth test
// GREATER, clear to 0): depth = near / distance, so precision is nearly uniform in log distance and a 10 km
// terrain is free of z-fighting with a 0.1 m near plane.
#pragma once

#include <array>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace krajina {

struct Camera {
  glm::dvec3 position_m{0.0};
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
  double fovY_deg = 60.0;
  double near_m = 0.1;

  glm::dvec3 forward() const;  // unit
  glm::dvec3 right() const;    // unit, horizontal
  glm::dvec3 up() const;       // unit, completes the right-handed basis

  // World directions relative to the camera -> view space (camera looks down −z). No translation.
  glm::mat4 viewRotation() const;
  // Reversed-Z, infinite far, depth in [0,1]. aspect = width / height.
  glm::mat4 projection(float aspect) const;
  // projection · viewRotation: maps (world position − position_m) to clip space.
  glm::mat4 viewProjectionRelative(float aspect) const;

  // Turns the camera by mouse-look deltas, pitch clamped to ±89°, yaw wrapped to [0, 360).
  void turn(double dyaw_deg, double dpitch_deg);
};

// Six planes (a, b, c, d) with a·x + b·y + c·z + d ≥ 0 inside, normalised. Built from a view-projection; the
// far plane of an infinite projection is degenerate and always passes.
struct Frustum {
  enum Plane { kLeft, kRight, kBottom, kTop, kNear, kFar };
  std::array<glm::vec4, 6> planes{};

  static Frustum fromViewProjection(const glm::mat4& view_projection);
  // Axis-aligned box, in the same space as the view-projection (camera-relative for viewProjectionRelative).
  bool intersectsBox(const glm::vec3& lo, const glm::vec3& hi) const;
  bool containsPoint(const glm::vec3& p) const;
};

}  // namespace krajina
