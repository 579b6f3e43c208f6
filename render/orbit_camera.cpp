#include "render/orbit_camera.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace tangible::render {

void OrbitCamera::frame(const glm::vec3& box_min, const glm::vec3& box_max) {
  target = 0.5f * (box_min + box_max);
  const float radius = std::max(0.5f * glm::length(box_max - box_min), 1e-3f);
  // The bounding sphere fits the vertical field of view with a small margin.
  distance = 1.15f * radius / std::sin(0.5f * fov_y);
  near_plane = distance * 0.01f;
  far_plane = distance * 20.0f;
}

void OrbitCamera::orbit(float dx_pixels, float dy_pixels) {
  yaw -= dx_pixels * 0.008f;
  pitch = std::clamp(pitch + dy_pixels * 0.008f, -1.5f, 1.5f);
}

void OrbitCamera::pan(float dx_pixels, float dy_pixels, float viewport_height) {
  const glm::mat4 v = view();
  const glm::vec3 right(v[0][0], v[1][0], v[2][0]);
  const glm::vec3 up(v[0][1], v[1][1], v[2][1]);
  // One pixel moves the target by the world size of a pixel at the target's depth.
  const float pixel = 2.0f * distance * std::tan(0.5f * fov_y) / std::max(viewport_height, 1.0f);
  target += (-dx_pixels * right + dy_pixels * up) * pixel;
}

void OrbitCamera::zoom(float steps) {
  distance = std::max(distance * std::pow(0.88f, steps), 1e-4f);
  near_plane = std::min(near_plane, distance * 0.05f);
}

glm::vec3 OrbitCamera::eye() const {
  const glm::vec3 dir(std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw));
  return target + distance * dir;
}

glm::mat4 OrbitCamera::view() const { return glm::lookAt(eye(), target, glm::vec3(0, 1, 0)); }

glm::mat4 OrbitCamera::projection(float aspect) const {
  return glm::perspective(fov_y, std::max(aspect, 1e-3f), near_plane, far_plane);
}

}  // namespace tangible::render
