#include "render/orbit_camera.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace tangible::render {

void OrbitCamera::frame(const glm::vec3& box_min, const glm::vec3& box_max, float aspect) {
  target = 0.5f * (box_min + box_max);
  const float radius = std::max(0.5f * glm::length(box_max - box_min), 1e-3f);
  distance = 1.0f;
  const glm::mat4 v = view();  // orientation only; the distance is solved below
  const glm::vec3 right(v[0][0], v[1][0], v[2][0]), up(v[0][1], v[1][1], v[2][1]);
  const glm::vec3 back = glm::normalize(eye() - target);  // towards the camera
  const float margin = 0.88f;
  const float tan_y = std::tan(0.5f * fov_y) * margin, tan_x = tan_y * std::max(aspect, 0.1f);
  float needed = 1e-3f;
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 corner((i & 1) ? box_max.x : box_min.x, (i & 2) ? box_max.y : box_min.y,
                           (i & 4) ? box_max.z : box_min.z);
    const glm::vec3 d = corner - target;
    const float z = glm::dot(d, back);  // > 0: nearer the camera than the target
    needed = std::max({needed, z + std::abs(glm::dot(d, right)) / tan_x, z + std::abs(glm::dot(d, up)) / tan_y});
  }
  distance = needed;
  near_plane = std::max(distance - 2.0f * radius, distance * 0.01f) * 0.5f;
  far_plane = distance + 40.0f * radius;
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
