#include "core/puppet/puppet_drag.h"

#include <Eigen/LU>
#include <cmath>

namespace tangible {

std::optional<Eigen::Vector2d> puppet_project(const PuppetCamera& camera, const Eigen::Vector3d& world) {
  const Eigen::Vector4d clip = camera.projection * camera.view * world.homogeneous();
  if (!(clip.w() > 0)) return std::nullopt;
  const Eigen::Vector2d ndc = clip.head<2>() / clip.w();
  return Eigen::Vector2d((ndc.x() + 1.0) * 0.5 * camera.size.x(), (1.0 - ndc.y()) * 0.5 * camera.size.y());
}

std::optional<PuppetRay> puppet_cursor_ray(const PuppetCamera& camera, const Eigen::Vector2d& pixel) {
  const Eigen::Matrix4d m = camera.projection * camera.view;
  Eigen::Matrix4d inv;
  bool invertible = false;
  Eigen::FullPivLU<Eigen::Matrix4d> lu(m);
  invertible = lu.isInvertible();
  if (!invertible || !(camera.size.x() > 0) || !(camera.size.y() > 0)) return std::nullopt;
  inv = lu.inverse();
  const double x = 2.0 * pixel.x() / camera.size.x() - 1.0;
  const double y = 1.0 - 2.0 * pixel.y() / camera.size.y();
  const Eigen::Vector4d n = inv * Eigen::Vector4d(x, y, -1.0, 1.0);
  const Eigen::Vector4d f = inv * Eigen::Vector4d(x, y, 1.0, 1.0);
  if (n.w() == 0 || f.w() == 0) return std::nullopt;
  PuppetRay r;
  r.origin = n.head<3>() / n.w();
  const Eigen::Vector3d d = f.head<3>() / f.w() - r.origin;
  if (!(d.norm() > 0)) return std::nullopt;
  r.direction = d.normalized();
  return r;
}

std::optional<Eigen::Quaterniond> puppet_rotate_drag(const PuppetCamera& camera, const Eigen::Vector3d& joint,
                                                     const Eigen::Vector3d& handle,
                                                     const Eigen::Vector2d& cursor) {
  const Eigen::Vector3d from = handle - joint;
  const double radius = from.norm();
  if (!(radius > 0)) return std::nullopt;
  const auto ray = puppet_cursor_ray(camera, cursor);
  if (!ray) return std::nullopt;
  // Ray o + t d against the sphere |x - joint| = radius.
  const Eigen::Vector3d oc = ray->origin - joint;
  const double b = oc.dot(ray->direction);
  const double c = oc.squaredNorm() - radius * radius;
  const double disc = b * b - c;
  Eigen::Vector3d to;
  if (disc >= 0) {
    double t = -b - std::sqrt(disc);  // the nearer crossing
    if (t < 0) t = -b + std::sqrt(disc);
    to = ray->origin + t * ray->direction - joint;
  } else {
    // Missed: the sphere's point nearest the ray (towards the ray's closest approach to the centre).
    const Eigen::Vector3d closest = oc - b * ray->direction;
    to = radius * closest.normalized();
  }
  return Eigen::Quaterniond::FromTwoVectors(from, to);
}

std::optional<Eigen::Vector3d> puppet_reach_target(const PuppetCamera& camera, const Eigen::Vector3d& handle,
                                                   const Eigen::Vector2d& cursor) {
  const auto ray = puppet_cursor_ray(camera, cursor);
  if (!ray) return std::nullopt;
  // The plane through the handle facing the camera: normal = the view's forward axis in world.
  const Eigen::Matrix3d r = camera.view.block<3, 3>(0, 0);
  const Eigen::Vector3d normal = r.transpose().col(2);  // the eye's z axis in world
  const double denom = normal.dot(ray->direction);
  if (std::abs(denom) < 1e-12) return std::nullopt;
  const double t = normal.dot(handle - ray->origin) / denom;
  return Eigen::Vector3d(ray->origin + t * ray->direction);
}

}  // namespace tangible
