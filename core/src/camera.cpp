#include "krajina/core/camera.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace krajina {

glm::dvec3 Camera::forward() const {
  const double yaw = glm::radians(yaw_deg), pitch = glm::radians(pitch_deg);
  return {std::sin(yaw) * std::cos(pitch), std::sin(pitch), -std::cos(yaw) * std::cos(pitch)};
}

glm::dvec3 Camera::right() const {
  const double yaw = glm::radians(yaw_deg);
  return {std::cos(yaw), 0.0, std::sin(yaw)};
}

glm::dvec3 Camera::up() const {
  return glm::cross(right(), forward());
}

glm::mat4 Camera::viewRotation() const {
  const glm::vec3 r(right()), u(up()), f(forward());
  // Rows are the camera axes; view space looks down −z.
  glm::mat4 m(1.0f);
  m[0][0] = r.x, m[1][0] = r.y, m[2][0] = r.z;
  m[0][1] = u.x, m[1][1] = u.y, m[2][1] = u.z;
  m[0][2] = -f.x, m[1][2] = -f.y, m[2][2] = -f.z;
  return m;
}

glm::mat4 Camera::projection(float aspect) const {
  const float f = 1.0f / float(std::tan(glm::radians(fovY_deg) * 0.5));
  glm::mat4 p(0.0f);
  p[0][0] = f / aspect;
  p[1][1] = f;
  p[2][3] = -1.0f;          // w_clip = −z_view (distance along the view axis)
  p[3][2] = float(near_m);  // z_clip = near  ->  depth = near / distance
  return p;
}

glm::mat4 Camera::viewProjectionRelative(float aspect) const {
  return projection(aspect) * viewRotation();
}

void Camera::turn(double dyaw_deg, double dpitch_deg) {
  yaw_deg = std::fmod(yaw_deg + dyaw_deg, 360.0);
  if (yaw_deg < 0.0) yaw_deg += 360.0;
  pitch_deg = std::clamp(pitch_deg + dpitch_deg, -89.0, 89.0);
}

Frustum Frustum::fromViewProjection(const glm::mat4& m) {
  // Gribb & Hartmann plane extraction, for clip depth in [0, w].
  auto row = [&](int r) {
    return glm::vec4(m[0][r], m[1][r], m[2][r], m[3][r]);
  };
  const glm::vec4 r0 = row(0), r1 = row(1), r2 = row(2), r3 = row(3);
  Frustum fr;
  fr.planes[kLeft] = r3 + r0;
  fr.planes[kRight] = r3 - r0;
  fr.planes[kBottom] = r3 + r1;
  fr.planes[kTop] = r3 - r1;
  // Reversed-Z: depth = z/w ≤ 1 is the near plane, depth ≥ 0 the (here infinitely distant) far plane.
  fr.planes[kNear] = r3 - r2;
  fr.planes[kFar] = r2;
  for (auto& p : fr.planes) {
    const float len = glm::length(glm::vec3(p));
    if (len > 0.0f) p /= len;
  }
  return fr;
}

bool Frustum::intersectsBox(const glm::vec3& lo, const glm::vec3& hi) const {
  for (const auto& p : planes) {
    // The box corner farthest along the plane normal; if even it is outside, the box is.
    const glm::vec3 v(p.x >= 0 ? hi.x : lo.x, p.y >= 0 ? hi.y : lo.y, p.z >= 0 ? hi.z : lo.z);
    if (glm::dot(glm::vec3(p), v) + p.w < 0.0f) return false;
  }
  return true;
}

bool Frustum::containsPoint(const glm::vec3& v) const {
  for (const auto& p : planes)
    if (glm::dot(glm::vec3(p), v) + p.w < 0.0f) return false;
  return true;
}

}  // namespace krajina
