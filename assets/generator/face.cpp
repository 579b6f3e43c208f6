// The face: a fox-like creature head on a bust, 0.6 m tall, for blend shapes driven by a joint (issue 18;
// paper §5, Fig. 15). Five joints (neck, head, jaw, two ears) and four expression targets in the paper's
// order: smile (the mouth a V), frown (a ^), mouth open, brows raised. The mouth is a groove carved into
// the muzzle; opening it stretches the groove's dark inside.
//
// The clips move the head as if the paper's joint drove the expressions: the head's rotation relative to
// bind is joint_rotation of angles (core/device/joint_angles.h, bone along +x: twist about world x, bend a
// about z, bend b about y) that are linear in the weights: it rolls with smile - frown (bend a, 16 degrees
// for full weight), pitches back as the mouth opens (twist, -14) and turns with the brows (bend b, 18), so
// that a mapping fitted to the samples (core/device/morph_mapping.h) finds that joint's law again. The neck
// and ears move on their own.
#include <cmath>

#include "core/device/joint_angles.h"
#include "creature.h"

namespace tangible::gen {
namespace {
using V = Eigen::Vector3d;

// Compact bump: 1 at 0, 0 from |x| >= 1, smooth.
double bump(double x) { return std::abs(x) >= 1 ? 0.0 : (1 - x * x) * (1 - x * x); }

double segment_distance(const V& p, const V& a, const V& b) {
  const V ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// The mouth: a line across the front of the muzzle.
constexpr double kMouthY = 0.236;      // height of its centre line (metres)
constexpr double kMouthHalf = 0.055;   // half its width
// How much a point belongs to the front of the muzzle (0 behind z = 0.09, 1 in front of z = 0.13).
double front(const V& p) { return smooth((p.z() - 0.09) / 0.04); }

// Offsets of the mouth corners for smile (sign +1) and frown (-1).
V mouth_corners(const V& p, double sign, double lift) {
  const double u = p.x() / kMouthHalf, beyond = std::abs(p.x()) - kMouthHalf;
  const double lateral = beyond <= 0 ? 1.0 : bump(beyond / 0.035);  // the whole mouth, fading past its corners
  const double w = lateral * bump((p.y() - kMouthY) / 0.045) * front(p);
  const double corner = std::min(u * u, 1.0);
  return w * V(0, sign * lift * corner + (sign < 0 ? 0.003 * (1 - corner) : 0.0), -0.004 * corner);
}

struct Brow {
  V inner, outer;
};
Brow brow(double s) { return {V(s * 0.024, 0.418, 0.124), V(s * 0.094, 0.422, 0.076)}; }

}  // namespace

Creature make_face() {
  Creature c;
  c.name = "face";
  c.cell = 0.0025;
  c.body_triangles = 22000;
  const int fur = c.part("fur", 0.72f, 0.26f, 0.06f);
  const int muzzle = c.part("muzzle", 0.86f, 0.74f, 0.58f);
  const int eyes = c.part("eyes", 0.90f, 0.90f, 0.86f);
  const int pupil = c.part("pupils", 0.015f, 0.02f, 0.03f);
  const int nose = c.part("nose", 0.04f, 0.025f, 0.025f);
  const int mouth = c.part("mouth", 0.22f, 0.015f, 0.03f);
  const int brows = c.part("brows", 0.30f, 0.09f, 0.02f);
  const int inner_ear = c.part("inner ears", 0.80f, 0.42f, 0.40f);

  const int neck = c.joint("neck", -1, V(0, 0.08, -0.01));
  const int head = c.joint("head", neck, V(0, 0.20, 0.0));
  const int jaw = c.joint("jaw", head, V(0, 0.27, 0.05));
  c.ellipsoid(neck, V(0, 0.03, -0.01), V(0.21, 0.065, 0.11), fur, 0.05);   // shoulders
  c.capsule(neck, V(0, 0.23, 0.0), 0.07, 0.065, fur, 0.04);
  c.ellipsoid(head, V(0, 0.33, -0.005), V(0.15, 0.135, 0.14), fur, 0.05);  // cranium
  for (int side = 0; side < 2; ++side) {
    const double s = side_sign(side);
    c.ellipsoid(head, V(s * 0.08, 0.27, 0.07), V(0.065, 0.055, 0.06), fur, 0.04);  // cheek
  }
  c.ellipsoid(head, V(0, 0.255, 0.105), V(0.08, 0.055, 0.07), muzzle, 0.035);
  c.ellipsoid(jaw, V(0, 0.215, 0.105), V(0.05, 0.03, 0.05), muzzle, 0.03);  // chin
  c.ellipsoid(head, V(0, 0.283, 0.172), V(0.026, 0.018, 0.016), nose, 0.01);
  // The mouth groove, 14 mm wide and 6 mm deep, along the muzzle's front.
  const int mouth_points = 9;
  V previous;
  for (int i = 0; i < mouth_points; ++i) {
    const double x = kMouthHalf * (2.0 * i / (mouth_points - 1) - 1.0);
    const double ex = x / 0.08, ey = (kMouthY - 0.255) / 0.055;
    const V p(x, kMouthY, 0.105 + 0.07 * std::sqrt(std::max(0.0, 1 - ex * ex - ey * ey)) + 0.001);
    if (i > 0) c.segment(head, previous, p, 0.007, 0.007, mouth, 0.003).subtract = true;
    previous = p;
  }
  for (int side = 0; side < 2; ++side) {
    const double s = side_sign(side);
    c.ellipsoid(head, V(s * 0.058, 0.35, 0.112), V(0.042, 0.046, 0.04), eyes, 0.012);
    c.ellipsoid(head, V(s * 0.056, 0.348, 0.143), V(0.02, 0.024, 0.012), pupil, 0.003);
    c.ellipsoid(head, V(s * 0.05, 0.358, 0.1535), V(0.0055, 0.0055, 0.004), eyes, 0.002);  // glint
    const Brow b = brow(s);
    c.segment(head, b.inner, b.outer, 0.011, 0.008, brows, 0.012);
    const int ear = c.joint(std::string("ear") + side_suffix(side), head, V(s * 0.10, 0.42, -0.02));
    c.capsule(ear, V(s * 0.19, 0.56, -0.045), 0.05, 0.012, fur, 0.03);
    c.segment(ear, V(s * 0.115, 0.445, 0.012), V(s * 0.178, 0.535, -0.012), 0.028, 0.006, inner_ear, 0.008);
  }

  // Expressions, in the paper's order (target 0 .. 3).
  c.morphs.push_back({"smile", [=](const V& p, int part) {
    if (part == eyes || part == pupil) return V(0, 0, 0);
    V d = mouth_corners(p, +1, 0.016);
    for (int side = 0; side < 2; ++side)  // the cheeks rise
      d.y() += 0.006 * bump((p - V(side_sign(side) * 0.07, 0.265, 0.115)).norm() / 0.045);
    return d;
  }});
  c.morphs.push_back({"frown", [=](const V& p, int part) {
    if (part == eyes || part == pupil) return V(0, 0, 0);
    V d = mouth_corners(p, -1, 0.014);
    for (int side = 0; side < 2; ++side)  // the inner ends of the brows come down
      d.y() -= 0.006 * bump((p - brow(side_sign(side)).inner).norm() / 0.03);
    return d;
  }});
  c.morphs.push_back({"mouth open", [=](const V& p, int part) {
    if (part == eyes || part == pupil) return V(0, 0, 0);
    const double lateral = bump(p.x() / 0.085) * front(p);
    const double below = smooth((kMouthY - p.y()) / 0.006 + 0.5);  // 0 above the line, 1 below
    const double chin = smooth((p.y() - 0.14) / 0.06);              // the neck stays
    const double lower = below * chin * lateral;
    const double upper = (1 - below) * bump((p.y() - kMouthY) / 0.05) * lateral;
    return V(0, -0.034 * lower + 0.005 * upper, -0.01 * lower);
  }});
  c.morphs.push_back({"brows up", [=](const V& p, int part) {
    if (part == eyes || part == pupil) return V(0, 0, 0);
    double w = 0;
    for (int side = 0; side < 2; ++side) {
      const Brow b = brow(side_sign(side));
      w = std::max(w, bump(segment_distance(p, b.inner, b.outer) / 0.035));
    }
    return V(0, 0.014 * w, 0);
  }});

  const JointIndex J{c.names};
  // The head as the paper's joint: degrees of roll (bend a), pitch (twist) and turn (bend b) per unit of
  // smile - frown, mouth open and brows up.
  // The rotation is made from those angles exactly (twist split evenly, as the inverse reads it back), then
  // written as the Euler angles KeyPose holds.
  auto drive_head = [J](KeyPose& p) {
    const std::vector<double>& w = p.weights;
    const double twist = -14.0 * kDegree * w[2];
    const Eigen::Matrix3d r =
        joint_rotation({0.5 * twist, 16.0 * kDegree * (w[0] - w[1]), 18.0 * kDegree * w[3], 0.5 * twist})
            .toRotationMatrix();
    // r = Rz(z) Ry(y) Rx(x) (creature.h), away from y = +-90 degrees.
    const V euler(std::atan2(r(2, 1), r(2, 2)), std::asin(std::clamp(-r(2, 0), -1.0, 1.0)), std::atan2(r(1, 0), r(0, 0)));
    p.euler_deg[J("head")] += euler / kDegree;
  };
  auto ears = [J](KeyPose& p, double perk, double back) {
    for (int side = 0; side < 2; ++side) set_side(p, J("ear", side), side, -back, 0, -perk);
  };

  // Expressions: a tour of the four targets and some mixes (smile, laugh, surprise, brows, frown, groan).
  c.clips.push_back({"expressions", 12, 6.6, true, [=](double ph, KeyPose& p) {
    static const double key[11][4] = {{0, 0, 0, 0},     {0.5, 0, 0, 0},   {1, 0, 0, 0},   {0.8, 0, 0.5, 0.3},
                                      {0, 0, 1, 0.9},    {0, 0, 0.4, 1},   {0, 0, 0, 0.4}, {0, 0.5, 0, 0},
                                      {0, 1, 0, 0},      {0, 1, 0.6, 0},   {0, 0.3, 0.2, 0}};
    const int k = static_cast<int>(std::lround(ph * 11)) % 11;
    p.weights.assign(key[k], key[k] + 4);
    drive_head(p);
    const double a = kTau * ph;
    p.euler_deg[J("neck")] += V(2.0 * std::sin(a), 3.0 * std::sin(2 * a), 0);
    ears(p, 12 * p.weights[0] + 8 * p.weights[3], 20 * p.weights[1]);
  }});
  // Talk: the mouth opens and closes on syllables, the brows lift on the stressed ones.
  c.clips.push_back({"talk", 10, 2.7, true, [=](double ph, KeyPose& p) {
    static const double open[9] = {0, 0.8, 0.3, 0.9, 0.2, 0.6, 1.0, 0.4, 0.7};
    static const double brows_up[9] = {0, 0.3, 0, 0.6, 0, 0, 0.8, 0.2, 0};
    const int k = static_cast<int>(std::lround(ph * 9)) % 9;
    p.weights = {0.25 + 0.1 * std::sin(kTau * ph), 0, open[k], brows_up[k]};
    drive_head(p);
    p.euler_deg[J("neck")] += V(3.0 * std::sin(kTau * ph), 0, 0);
    ears(p, 6 * brows_up[k], 0);
  }});
  // Look around: the neck turns, the head tilts, the ears twitch and the jaw chews; no expression.
  c.clips.push_back({"look-around", 9, 3.2, true, [=](double ph, KeyPose& p) {
    const double a = kTau * ph;
    p.euler_deg[J("neck")] += V(0, 25.0 * std::sin(a), 0);
    p.euler_deg[J("head")] += V(8.0 * std::sin(2 * a), 10.0 * std::sin(a), 6.0 * std::sin(a + 1.0));
    p.euler_deg[J("jaw")] += V(6.0 * std::max(0.0, std::sin(3 * a)), 0, 0);
    ears(p, 10 * std::sin(2 * a), 6 * std::max(0.0, std::cos(a)));
  }});
  return c;
}

}  // namespace tangible::gen
