// puppet_drag: screen-space handle dragging for the mouse puppet (issue 27), pure math for the window
// (app/gui) and its scripted tests. The camera is given as plain matrices; no GL.
//
// Conventions: `view` (world -> eye) and `projection` (eye -> clip) are 4x4 column-vector matrices as
// OpenGL uses them; the viewport is `size` pixels with (0, 0) at the top-left corner and y down (as
// mouse events give it). A pixel p maps to NDC x = 2 p.x / w - 1, y = 1 - 2 p.y / h.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

namespace tangible {

struct PuppetCamera {
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();
  Eigen::Vector2d size = Eigen::Vector2d(1, 1);  // viewport, pixels
};

struct PuppetRay {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();      // world
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // world, unit
};

// Pixel of a world point; nullopt behind the camera (clip w <= 0) or for a singular camera.
std::optional<Eigen::Vector2d> puppet_project(const PuppetCamera& camera, const Eigen::Vector3d& world);
// The world ray through a pixel (from the near plane, away from the camera); nullopt for a singular camera.
std::optional<PuppetRay> puppet_cursor_ray(const PuppetCamera& camera, const Eigen::Vector2d& pixel);

// Rotate drag (arcball about the joint in screen space, whatever the bone's length): the world rotation
// about `joint` (world point) that takes `handle` (the world point under the cursor when the drag began,
// or where the handle is now) to the point of the sphere about `joint` through `handle` that lies under
// `cursor` (the nearer of the ray's two crossings; where the ray misses the sphere, the sphere's point
// nearest the ray, on its silhouette). Applied to the bone (PuppetSession::rotate_driven), the handle
// lands under the cursor whenever the cursor is over the sphere's disc. nullopt: a handle at the joint,
// or a singular camera.
std::optional<Eigen::Quaterniond> puppet_rotate_drag(const PuppetCamera& camera, const Eigen::Vector3d& joint,
                                                     const Eigen::Vector3d& handle,
                                                     const Eigen::Vector2d& cursor);

// Reach drag: the world target under `cursor` at the depth of `handle` (the plane through it facing the
// camera), as a reach handle follows the mouse. nullopt for a singular camera or a ray along the plane.
std::optional<Eigen::Vector3d> puppet_reach_target(const PuppetCamera& camera, const Eigen::Vector3d& handle,
                                                   const Eigen::Vector2d& cursor);

}  // namespace tangible
