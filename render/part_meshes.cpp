#include "render/part_meshes.h"

#include <cmath>
#include <numbers>

#include "core/rig/transform.h"

namespace tangible::render {
namespace {


void add_vertex(PartMesh& m, const Eigen::Vector3f& p, const Eigen::Vector3f& n, PartTone tone) {
  m.positions.push_back(p);
  m.normals.push_back(n);
  m.tones.push_back(tone);
}

void add_quad(PartMesh& m, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
}

// A flat disc cap of a cylinder along x at `x`, facing `nx` (+1 or -1).
void add_cap(PartMesh& m, float x, float radius, float nx, PartTone tone, int segments) {
  const uint32_t centre = static_cast<uint32_t>(m.positions.size());
  const Eigen::Vector3f n(nx, 0, 0);
  add_vertex(m, {x, 0, 0}, n, tone);
  for (int i = 0; i <= segments; ++i) {
    const float t = 2 * std::numbers::pi_v<float> * i / segments;
    add_vertex(m, {x, radius * std::cos(t), radius * std::sin(t)}, n, tone);
  }
  for (int i = 0; i < segments; ++i) {
    const uint32_t a = centre + 1 + i, b = centre + 2 + i;
    if (nx > 0) m.indices.insert(m.indices.end(), {centre, a, b});
    else m.indices.insert(m.indices.end(), {centre, b, a});
  }
}

// Twist ring: a cylinder with raised grip ridges, so its turn is visible.
PartMesh twist_ring(float x0, float x1, float radius) {
  PartMesh ring = cylinder_x(x0, x1, radius, PartTone::kAccent);
  const int ridges = 12;
  for (int i = 0; i < ridges; ++i) {
    const float t = 2 * std::numbers::pi_v<float> * i / ridges;
    const Eigen::Isometry3f place(Eigen::AngleAxisf(t, Eigen::Vector3f::UnitX()));
    ring.append(box_mesh({x0 + 1.0f, radius - 0.5f, -0.9f}, {x1 - 1.0f, radius + 1.0f, 0.9f}, PartTone::kAccent),
                place);
  }
  // One white index mark: shows the ring's twist angle.
  ring.append(box_mesh({x0 + 0.5f, -1.2f, radius - 0.2f}, {x1 - 0.5f, 1.2f, radius + 0.8f}, PartTone::kLabel));
  return ring;
}

// Which segments (a b c d e f g) each digit lights.
constexpr uint8_t kSegments[10] = {0x3F, 0x06, 0x5B, 0x4F, 0x66, 0x6D, 0x7D, 0x07, 0x7F, 0x6F};

}  // namespace

void PartMesh::append(const PartMesh& other, const Eigen::Isometry3f& transform) {
  const uint32_t base = static_cast<uint32_t>(positions.size());
  for (int i = 0; i < other.vertex_count(); ++i) {
    positions.push_back(transform * other.positions[i]);
    normals.push_back((transform.linear() * other.normals[i]).normalized());
    tones.push_back(other.tones[i]);
  }
  for (uint32_t idx : other.indices) indices.push_back(base + idx);
}

Eigen::AlignedBox3f PartMesh::bounds() const {
  Eigen::AlignedBox3f box;
  for (const Eigen::Vector3f& p : positions) box.extend(p);
  return box;
}

PartMesh cylinder_x(float x0, float x1, float radius, PartTone tone, int segments) {
  PartMesh m;
  for (int i = 0; i <= segments; ++i) {
    const float t = 2 * std::numbers::pi_v<float> * i / segments;
    const Eigen::Vector3f n(0, std::cos(t), std::sin(t));
    add_vertex(m, {x0, radius * n.y(), radius * n.z()}, n, tone);
    add_vertex(m, {x1, radius * n.y(), radius * n.z()}, n, tone);
  }
  for (int i = 0; i < segments; ++i) {
    const uint32_t a = 2 * i, b = 2 * i + 1, c = 2 * i + 3, d = 2 * i + 2;
    add_quad(m, a, d, c, b);
  }
  add_cap(m, x0, radius, -1.0f, tone, segments);
  add_cap(m, x1, radius, +1.0f, tone, segments);
  return m;
}

PartMesh box_mesh(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, PartTone tone) {
  PartMesh m;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = side ? 1.0f : -1.0f;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const uint32_t first = static_cast<uint32_t>(m.positions.size());
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3f p;
        p[axis] = side ? hi[axis] : lo[axis];
        p[u] = (k == 1 || k == 2) ? hi[u] : lo[u];
        p[v] = (k >= 2) ? hi[v] : lo[v];
        add_vertex(m, p, n, tone);
      }
      // (u, v) corners in order lo-lo, hi-lo, hi-hi, lo-hi; u x v = +axis.
      if (side) add_quad(m, first, first + 1, first + 2, first + 3);
      else add_quad(m, first, first + 3, first + 2, first + 1);
    }
  }
  return m;
}

PartMesh sphere_mesh(float radius, PartTone tone, int segments) {
  PartMesh m;
  const int rings = segments / 2;
  for (int r = 0; r <= rings; ++r) {
    const float phi = std::numbers::pi_v<float> * r / rings;
    for (int s = 0; s <= segments; ++s) {
      const float t = 2 * std::numbers::pi_v<float> * s / segments;
      const Eigen::Vector3f n(std::cos(phi), std::sin(phi) * std::cos(t), std::sin(phi) * std::sin(t));
      add_vertex(m, radius * n, n, tone);
    }
  }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = r * (segments + 1) + s, b = a + 1, c = a + segments + 2, d = a + segments + 1;
      add_quad(m, a, d, c, b);
    }
  return m;
}

PartMesh digit_mesh(int digit, float height, float depth, PartTone tone) {
  PartMesh m;
  if (digit < 0 || digit > 9) return m;
  const float h = height / 2, w = 0.3f * height, t = 0.09f * height;
  // Segment boxes in the xy plane: horizontal (a, g, d) and vertical (b, c, e, f).
  struct Seg { float x0, y0, x1, y1; };
  const Seg segs[7] = {
      {-w, h - t, w, h + t},  {w - t, 0, w + t, h},   {w - t, -h, w + t, 0},  {-w, -h - t, w, -h + t},
      {-w - t, -h, -w + t, 0}, {-w - t, 0, -w + t, h}, {-w, -t, w, t}};
  for (int s = 0; s < 7; ++s)
    if (kSegments[digit] & (1 << s))
      m.append(box_mesh({segs[s].x0, segs[s].y0, 0}, {segs[s].x1, segs[s].y1, depth}, tone));
  return m;
}

JointMeshes joint_meshes(const PartDimensions& dims) {
  const float pivot = static_cast<float>(dims.joint_inlet_to_pivot);
  const float out = static_cast<float>(dims.joint_pivot_to_outlet);
  JointMeshes j;
  // Inlet half, inlet frame: socket, body, twist ring 1, neck, fork around hinge A (pins along z).
  PartMesh& in = j.inlet_half;
  in.append(cylinder_x(0.0f, 5.0f, 8.5f, PartTone::kInlet));
  in.append(cylinder_x(5.0f, 12.0f, 7.5f, PartTone::kBody));
  in.append(twist_ring(12.0f, 21.0f, 10.0f));
  in.append(cylinder_x(21.0f, pivot - 9.5f, 7.0f, PartTone::kBody));
  in.append(box_mesh({pivot - 9.6f, -6.0f, -10.5f}, {pivot - 6.6f, 6.0f, 10.5f}, PartTone::kBody));
  for (float side : {-1.0f, 1.0f}) {
    in.append(box_mesh({pivot - 6.6f, -4.5f, side > 0 ? 7.5f : -10.5f}, {pivot + 4.5f, 4.5f, side > 0 ? 10.5f : -7.5f},
                       PartTone::kBody));
    // Hinge A pin boss, a short cylinder along z through the pivot.
    const Eigen::Isometry3f along_z = Eigen::Translation3f(pivot, 0, 0) *
                                      Eigen::AngleAxisf(side * -std::numbers::pi_v<float> / 2, Eigen::Vector3f::UnitY());
    in.append(cylinder_x(7.0f, 11.5f, 4.5f, PartTone::kAccent, 20), along_z);
  }
  // Cross at the pivot: arm along z (hinge A) and arm along y (hinge B).
  PartMesh& cross = j.cross;
  cross.append(box_mesh({-3.2f, -3.2f, -3.2f}, {3.2f, 3.2f, 3.2f}, PartTone::kAccent));
  cross.append(cylinder_x(-7.5f, 7.5f, 2.4f, PartTone::kAccent, 16),
               Eigen::Isometry3f(Eigen::AngleAxisf(std::numbers::pi_v<float> / 2, Eigen::Vector3f::UnitY())));
  cross.append(cylinder_x(-7.5f, 7.5f, 2.4f, PartTone::kAccent, 16),
               Eigen::Isometry3f(Eigen::AngleAxisf(std::numbers::pi_v<float> / 2, Eigen::Vector3f::UnitZ())));
  // Outlet half, pivot frame after both bends: fork on hinge B (pins along y), twist ring 2, outlet plug.
  PartMesh& o = j.outlet_half;
  for (float side : {-1.0f, 1.0f}) {
    o.append(box_mesh({-4.5f, side > 0 ? 7.5f : -10.5f, -4.5f}, {6.6f, side > 0 ? 10.5f : -7.5f, 4.5f},
                      PartTone::kBody));
    const Eigen::Isometry3f along_y(Eigen::AngleAxisf(side * std::numbers::pi_v<float> / 2, Eigen::Vector3f::UnitZ()));
    o.append(cylinder_x(7.0f, 11.5f, 4.5f, PartTone::kAccent, 20), along_y);
  }
  o.append(box_mesh({6.6f, -10.5f, -6.0f}, {9.6f, 10.5f, 6.0f}, PartTone::kBody));
  o.append(cylinder_x(9.6f, 13.0f, 7.0f, PartTone::kBody));
  o.append(twist_ring(13.0f, 22.0f, 10.0f));
  o.append(cylinder_x(22.0f, out - 4.6f, 7.5f, PartTone::kBody));
  o.append(cylinder_x(out - 4.6f, out, 6.0f, PartTone::kOutlet));
  return j;
}

PartMesh splitter_mesh(const SplitterType& type, const PartDimensions& dims) {
  const float hub = static_cast<float>(dims.splitter_inlet_to_centre);
  const float arm = static_cast<float>(dims.splitter_centre_to_outlet);
  PartMesh m;
  m.append(cylinder_x(0.0f, 5.0f, 8.5f, PartTone::kInlet));
  m.append(cylinder_x(5.0f, hub - 8.0f, 7.5f, PartTone::kBody));
  m.append(sphere_mesh(10.0f, PartTone::kBody), Eigen::Isometry3f(Eigen::Translation3f(hub, 0, 0)));
  for (int k = 0; k < static_cast<int>(type.outlet_directions.size()); ++k) {
    const Eigen::Vector3f d = type.outlet_directions[k].cast<float>().normalized();
    // Arm frame: origin at the hub centre, +x along the outlet.
    const Eigen::Isometry3f frame = Eigen::Translation3f(hub, 0, 0) *
                                    from_two_vectors(Eigen::Vector3f::UnitX(), d);
    m.append(cylinder_x(6.0f, arm - 4.6f, 7.0f, PartTone::kBody), frame);
    m.append(cylinder_x(arm - 4.6f, arm, 6.0f, PartTone::kOutlet), frame);
    // Outlet number on the arm's side: a flat white-rimmed tag facing away from the inlet where possible.
    const Eigen::Vector3f x = Eigen::Vector3f::UnitX();
    Eigen::Vector3f n = x - x.dot(d) * d;
    if (n.norm() < 0.3f) n = Eigen::Vector3f::UnitZ() - Eigen::Vector3f::UnitZ().dot(d) * d;
    n.normalize();
    Eigen::Matrix3f basis;  // columns: glyph right, glyph up (= outlet direction), glyph normal
    basis.col(1) = d;
    basis.col(2) = n;
    basis.col(0) = d.cross(n);
    Eigen::Isometry3f glyph = Eigen::Isometry3f::Identity();
    glyph.linear() = basis;
    glyph.translation() = Eigen::Vector3f(hub, 0, 0) + d * (arm - 9.2f) + n * 6.8f;
    m.append(digit_mesh((k + 1) % 10, 7.0f, 0.9f, PartTone::kLabel), glyph);
  }
  return m;
}

}  // namespace tangible::render
