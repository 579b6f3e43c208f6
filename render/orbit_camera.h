// OrbitCamera: a camera orbiting a target point (yaw about world +Y, pitch, distance), with pan and zoom.
// World frame: glTF scene space (+Y up, right-handed, metres). Angles in radians.
#pragma once

#include <glm/glm.hpp>

namespace tangible::render {

struct OrbitCamera {
  glm::vec3 target{0.0f};  // world point looked at
  float yaw = 0.6f;        // about +Y; 0 looks along -Z (camera on +Z)
  float pitch = 0.35f;     // above the horizon, clamped to (-1.5, 1.5)
  float distance = 3.0f;   // from target, world units
  float fov_y = 0.7f;      // vertical field of view
  float near_plane = 0.01f, far_plane = 100.0f;

  // Frames an axis-aligned box (world min/max corners) from the current yaw and pitch: target at its
  // centre, distance so that all 8 corners fit a viewport of `aspect` (width / height) with a margin,
  // clip planes scaled to it.
  void frame(const glm::vec3& box_min, const glm::vec3& box_max, float aspect = 1.6f);

  // Interaction, in pixels of a viewport `viewport_height` pixels high.
  void orbit(float dx_pixels, float dy_pixels);
  void pan(float dx_pixels, float dy_pixels, float viewport_height);
  void zoom(float steps);  // > 0 moves closer; one mouse-wheel notch = 1 step

  glm::vec3 eye() const;
  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;  // aspect = width / height
};

}  // namespace tangible::render
