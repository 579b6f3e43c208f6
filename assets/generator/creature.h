// Creature: the design of one demo character as plain data, before meshing. Joints are placed in world
// bind space (metres, +Y up, the creature faces +Z, its left is +X) with identity bind rotations, so a
// clip's local rotation of a joint is a rotation about world-aligned axes through the joint.
#pragma once

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tangible::gen {

constexpr double kTau = 6.28318530717958647692;  // a full turn, radians
constexpr double kDegree = kTau / 360.0;         // one degree, radians

// Smoothstep of x clamped to [0, 1]: 0 -> 0, 1 -> 1, zero slope at both ends (clip envelopes).
inline double smooth(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

// A solid attached to one joint; the body is the smooth union of all solids.
struct Shape {
  enum Kind { kCapsule, kEllipsoid } kind = kCapsule;
  int joint = -1;       // the joint that carries it
  int part = 0;         // index into Creature::parts (material)
  Eigen::Vector3d a{0, 0, 0}, b{0, 0, 0};  // capsule: segment ends; ellipsoid: a = centre
  double ra = 0.1, rb = 0.1;               // capsule: radius at a and b (metres)
  Eigen::Vector3d radii{0.1, 0.1, 0.1};    // ellipsoid: semi-axes in its own frame (metres)
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();  // ellipsoid: columns = its axes in world
  double blend = 0.03;  // smooth-union width with what came before (metres)
  // Carves the solid (a capsule) out of what came before (smooth subtraction, same blend) instead of
  // adding it: a groove such as a mouth. Vertices on the carved surface take this shape's part; their skin
  // comes from the other shapes (a carved shape has no joint of its own to follow).
  bool subtract = false;
};

// A wing membrane panel: a thin closed slab spanned between two chains of anchors. A chain is a polyline
// through its joints' positions (each plus an optional offset), then an end point carried by the last
// joint; along it, skin weights move linearly from one anchor's joint to the next.
struct Membrane {
  std::vector<int> chain_a, chain_b;  // joints from base to tip
  std::vector<Eigen::Vector3d> offset_a, offset_b;  // per anchor (world, metres); empty = none
  Eigen::Vector3d tip_a{0, 0, 0}, tip_b{0, 0, 0};  // end points beyond the last joints
  double sag = 0.25;                  // trailing-edge scallop depth, fraction of the chain length
  double thickness = 0.02;            // metres
  int part = 0;
};

struct Part {
  std::string name;
  Eigen::Vector4f color;  // linear RGBA
};

// Local rotations (Euler angles in degrees about x, y, z, applied as Rz * Ry * Rx) and a root offset,
// relative to the bind pose, at one key.
struct KeyPose {
  std::vector<Eigen::Vector3d> euler_deg;  // #J
  Eigen::Vector3d root_offset{0, 0, 0};    // metres, added to the root's bind translation
  std::vector<double> weights;             // #Creature::morphs blend-shape weights in [0, 1] (zeroed)
};

// A blend shape (morph target) of the body: every vertex's offset from its bind position (world bind
// space, metres), given that position and the vertex's part. Normal offsets follow from the displaced mesh.
struct MorphSpec {
  std::string name;
  std::function<Eigen::Vector3d(const Eigen::Vector3d& position, int part)> displacement;
};

struct ClipSpec {
  std::string name;
  int keys = 8;           // 4-12
  double duration = 1.0;  // seconds
  bool loop = true;       // a loop repeats its first key at the end (phase 1 == phase 0)
  // Fills the pose at phase in [0, 1] (already sized and zeroed).
  std::function<void(double phase, KeyPose& pose)> pose;
};

struct Creature {
  std::string name;
  double cell = 0.02;       // marching grid spacing (metres): sets the detail
  int body_triangles = 0;   // the meshed body is decimated to this many triangles (0: kept as meshed)
  std::vector<std::string> names;
  std::vector<int> parents;
  std::vector<Eigen::Vector3d> positions;  // world bind positions
  std::vector<Shape> shapes;
  std::vector<Membrane> membranes;
  std::vector<Part> parts;
  std::vector<ClipSpec> clips;
  std::vector<MorphSpec> morphs;  // blend shapes, written as one morph group over the whole body

  int joint(const std::string& name, int parent, const Eigen::Vector3d& position);
  int find(const std::string& name) const;  // -1 when absent
  int part(const std::string& name, float r, float g, float b);
  // A tapered capsule from joint j to `end` (world), radii ra at j, rb at end.
  Shape& capsule(int j, const Eigen::Vector3d& end, double ra, double rb, int part, double blend = 0.03);
  // A tapered capsule between two world points, carried by joint j.
  Shape& segment(int j, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra, double rb, int part,
                 double blend = 0.03);
  Shape& ellipsoid(int j, const Eigen::Vector3d& centre, const Eigen::Vector3d& radii, int part,
                   double blend = 0.05, const Eigen::Matrix3d& frame = Eigen::Matrix3d::Identity());
  int joint_count() const { return static_cast<int>(names.size()); }
};

// The demo creatures.
Creature make_dragon();
Creature make_scorpion();
Creature make_horse();
Creature make_dancer();
Creature make_face();  // a creature head with expression blend shapes (issue 18)

// Helpers for symmetric designs: x mirrored.
inline Eigen::Vector3d mirror(const Eigen::Vector3d& p) { return {-p.x(), p.y(), p.z()}; }
inline double side_sign(int side) { return side == 0 ? 1.0 : -1.0; }  // 0 = left (+x), 1 = right
inline const char* side_suffix(int side) { return side == 0 ? "_L" : "_R"; }

// Joint lookup by name for clip functions (holds a copy of the names, so clips can outlive the builder).
struct JointIndex {
  std::vector<std::string> names;
  int operator()(const std::string& name) const {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<int>(i);
    return -1;
  }
  int operator()(const std::string& name, int side) const { return (*this)(name + side_suffix(side)); }
};

// Sets the Euler angles of joint `j` for the side given (right-side angles about y and z are mirrored).
inline void set_side(KeyPose& p, int j, int side, double rx, double ry, double rz) {
  if (j < 0) return;
  const double s = side_sign(side);
  p.euler_deg[j] += Eigen::Vector3d(rx, s * ry, s * rz);
}

}  // namespace tangible::gen
