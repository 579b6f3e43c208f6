#include "creature.h"

namespace tangible::gen {

int Creature::joint(const std::string& name, int parent, const Eigen::Vector3d& position) {
  names.push_back(name);
  parents.push_back(parent);
  positions.push_back(position);
  return joint_count() - 1;
}

int Creature::find(const std::string& name) const {
  for (int i = 0; i < joint_count(); ++i)
    if (names[i] == name) return i;
  return -1;
}

int Creature::part(const std::string& name, float r, float g, float b) {
  for (size_t i = 0; i < parts.size(); ++i)
    if (parts[i].name == name) return static_cast<int>(i);
  parts.push_back(Part{name, Eigen::Vector4f(r, g, b, 1.0f)});
  return static_cast<int>(parts.size()) - 1;
}

Shape& Creature::capsule(int j, const Eigen::Vector3d& end, double ra, double rb, int part_index, double blend) {
  return segment(j, positions[j], end, ra, rb, part_index, blend);
}

Shape& Creature::segment(int j, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra, double rb,
                         int part_index, double blend) {
  Shape s;
  s.kind = Shape::kCapsule;
  s.joint = j;
  s.part = part_index;
  s.a = a;
  s.b = b;
  s.ra = ra;
  s.rb = rb;
  s.blend = blend;
  shapes.push_back(s);
  return shapes.back();
}

Shape& Creature::ellipsoid(int j, const Eigen::Vector3d& centre, const Eigen::Vector3d& radii, int part_index,
                           double blend, const Eigen::Matrix3d& frame) {
  Shape s;
  s.kind = Shape::kEllipsoid;
  s.joint = j;
  s.part = part_index;
  s.a = centre;
  s.radii = radii;
  s.frame = frame;
  s.blend = blend;
  shapes.push_back(s);
  return shapes.back();
}

}  // namespace tangible::gen
