// The dragon: 110 joints (hips and spine, a nine-joint neck, head with jaw and horns, a sixteen-joint
// tail, two wings with thumb and four three-joint fingers carrying membranes, four legs with four
// two-joint toes each), 4.7 m from snout to tail, 4.3 m wingspan.
#include <cmath>

#include "creature.h"

namespace tangible::gen {
namespace {
using V = Eigen::Vector3d;
}  // namespace

Creature make_dragon() {
  Creature c;
  c.name = "dragon";
  c.cell = 0.032;
  c.body_triangles = 24000;
  const int scales = c.part("scales", 0.10f, 0.28f, 0.12f);
  const int belly = c.part("belly", 0.62f, 0.52f, 0.22f);
  const int horn = c.part("horn", 0.78f, 0.72f, 0.58f);
  const int membrane = c.part("membrane", 0.45f, 0.08f, 0.10f);
  const int eyes = c.part("eyes", 0.95f, 0.75f, 0.05f);

  // Body.
  const int hips = c.joint("hips", -1, V(0, 1.0, -0.35));
  const int spine1 = c.joint("spine1", hips, V(0, 1.05, -0.05));
  const int spine2 = c.joint("spine2", spine1, V(0, 1.10, 0.25));
  const int spine3 = c.joint("spine3", spine2, V(0, 1.15, 0.55));
  const int chest = c.joint("chest", spine3, V(0, 1.20, 0.85));
  c.ellipsoid(hips, V(0, 1.0, -0.38), V(0.31, 0.31, 0.40), scales, 0.10);
  c.ellipsoid(spine1, V(0, 1.0, -0.05), V(0.34, 0.36, 0.33), scales, 0.10);
  c.ellipsoid(spine2, V(0, 1.04, 0.25), V(0.35, 0.38, 0.33), scales, 0.10);
  c.ellipsoid(spine3, V(0, 1.09, 0.55), V(0.33, 0.37, 0.31), scales, 0.10);
  c.ellipsoid(chest, V(0, 1.17, 0.85), V(0.31, 0.35, 0.30), scales, 0.10);
  c.ellipsoid(spine2, V(0, 0.84, 0.25), V(0.25, 0.22, 0.62), belly, 0.08);
  const int spine_joints[5] = {hips, spine1, spine2, spine3, chest};
  for (int k = 0; k < 5; ++k) {  // dorsal spikes
    const V base = c.positions[spine_joints[k]] + V(0, 0.30, 0);
    c.segment(spine_joints[k], base, base + V(0, 0.16, -0.07), 0.05, 0.016, horn, 0.04);
  }

  // Neck, head, jaw, horns.
  const V neck[10] = {V(0, 1.35, 1.10), V(0, 1.50, 1.25), V(0, 1.66, 1.38), V(0, 1.83, 1.48), V(0, 2.00, 1.56),
                      V(0, 2.16, 1.64), V(0, 2.30, 1.73), V(0, 2.42, 1.84), V(0, 2.50, 1.97), V(0, 2.55, 2.10)};
  int parent = chest;
  for (int i = 0; i < 9; ++i) {
    parent = c.joint("neck" + std::to_string(i + 1), parent, neck[i]);
    const double r0 = 0.24 - 0.012 * i, r1 = 0.24 - 0.012 * (i + 1);
    c.capsule(parent, neck[i + 1], r0, r1, scales, 0.05);
    c.segment(parent, neck[i] + V(0, -r0 * 0.45, r0 * 0.3), neck[i + 1] + V(0, -r1 * 0.45, r1 * 0.3), r0 * 0.6,
              r1 * 0.6, belly, 0.04);
  }
  const int head = c.joint("head", parent, neck[9]);
  c.segment(head, neck[9], V(0, 2.47, 2.66), 0.15, 0.085, scales, 0.05);
  c.ellipsoid(head, V(0, 2.60, 2.20), V(0.16, 0.13, 0.20), scales, 0.05);
  for (int side = 0; side < 2; ++side) {
    const double s = side_sign(side);
    c.ellipsoid(head, V(s * 0.11, 2.64, 2.33), V(0.035, 0.03, 0.04), eyes, 0.01);
    c.segment(head, V(s * 0.09, 2.70, 2.30), V(s * 0.05, 2.58, 2.55), 0.04, 0.025, scales, 0.03);  // brow
  }
  const int jaw = c.joint("jaw", head, V(0, 2.47, 2.13));
  c.capsule(jaw, V(0, 2.34, 2.60), 0.10, 0.055, belly, 0.02);
  for (int side = 0; side < 2; ++side) {
    const double s = side_sign(side);
    const int h = c.joint(std::string("horn") + side_suffix(side), head, V(s * 0.10, 2.68, 2.10));
    c.capsule(h, V(s * 0.22, 2.86, 1.78), 0.055, 0.026, horn, 0.02);
  }

  // Tail: sixteen joints tapering to a spade.
  parent = hips;
  V previous;
  for (int i = 0; i < 16; ++i) {
    const double t = i, t1 = i + 1;
    const V p(0, 0.95 - 0.05 * t + 0.0022 * t * t, -0.72 - 0.2 * t);
    const V q(0, 0.95 - 0.05 * t1 + 0.0022 * t1 * t1, -0.72 - 0.2 * t1);
    parent = c.joint("tail" + std::to_string(i + 1), parent, p);
    c.capsule(parent, q, 0.25 - 0.0135 * t, 0.25 - 0.0135 * t1, scales, 0.05);
    if (i % 2 == 0 && i < 12) c.segment(parent, p + V(0, 0.22 - 0.012 * t, 0), p + V(0, 0.32 - 0.015 * t, -0.08), 0.04, 0.014, horn, 0.03);
    previous = q;
  }
  c.ellipsoid(parent, previous + V(0, 0.0, -0.10), V(0.15, 0.045, 0.15), horn, 0.04);

  // Wings: upper arm, forearm, hand, thumb and four fingers of three joints each, with membranes.
  for (int side = 0; side < 2; ++side) {
    const double s = side_sign(side);
    const std::string x = side_suffix(side);
    const V shoulder(s * 0.30, 1.55, 0.85), elbow(s * 0.95, 1.80, 0.55), wrist(s * 1.70, 1.90, 0.95);
    const int upper = c.joint("wing_upper" + x, chest, shoulder);
    const int fore = c.joint("wing_fore" + x, upper, elbow);
    const int hand = c.joint("wing_hand" + x, fore, wrist);
    c.capsule(upper, elbow, 0.10, 0.065, scales, 0.06);
    c.capsule(fore, wrist, 0.06, 0.045, scales, 0.03);
    c.ellipsoid(hand, wrist, V(0.065, 0.055, 0.065), scales, 0.03);
    const int thumb = c.joint("wing_thumb" + x, hand, wrist + V(s * 0.05, 0.02, 0.05));
    c.capsule(thumb, wrist + V(s * 0.12, 0.06, 0.19), 0.04, 0.026, horn, 0.015);
    std::vector<std::vector<int>> fingers;
    std::vector<V> tips;
    const double angle[4] = {10, 40, 70, 100}, length[4] = {1.95, 1.75, 1.5, 1.2};
    const double fraction[3] = {0.0, 0.42, 0.74}, radius[4] = {0.05, 0.042, 0.036, 0.03};
    for (int f = 0; f < 4; ++f) {
      const double a = angle[f] * kDegree;
      const V dir = V(s * std::cos(a), -0.10, -std::sin(a)).normalized();
      const V base = wrist + 0.07 * dir;
      std::vector<int> chain;
      int j = hand;
      for (int k = 0; k < 3; ++k) {
        j = c.joint("finger" + std::to_string(f + 1) + "_" + std::to_string(k + 1) + x, j,
                    base + fraction[k] * length[f] * dir);
        const V end = base + (k < 2 ? fraction[k + 1] : 1.0) * length[f] * dir;
        c.capsule(j, end, radius[k], radius[k + 1], scales, 0.015);
        chain.push_back(j);
      }
      fingers.push_back(chain);
      tips.push_back(base + length[f] * dir);
    }
    for (int f = 0; f < 3; ++f) {
      Membrane m;
      m.chain_a = fingers[f];
      m.chain_b = fingers[f + 1];
      m.tip_a = tips[f];
      m.tip_b = tips[f + 1];
      m.sag = 0.16;
      m.thickness = 0.022;
      m.part = membrane;
      c.membranes.push_back(m);
    }
    Membrane last;  // from the last finger to the forearm and the flank
    last.chain_a = fingers[3];
    last.tip_a = tips[3];
    last.chain_b = {fore, spine3, spine1};
    last.offset_b = {V::Zero(), V(s * 0.30, 0.12, 0), V(s * 0.31, 0.08, 0)};
    last.tip_b = V(s * 0.28, 1.08, -0.55);
    last.sag = 0.12;
    last.thickness = 0.022;
    last.part = membrane;
    c.membranes.push_back(last);
  }

  // Legs: thigh (upper arm), shin (forearm), foot (hand), three forward toes and a dewclaw.
  for (int side = 0; side < 2; ++side)
    for (int front = 0; front < 2; ++front) {
      const double s = side_sign(side);
      const std::string x = side_suffix(side);
      const double z = front ? 0.85 : -0.35;
      const V top(s * (front ? 0.30 : 0.33), front ? 0.98 : 0.95, z);
      const V knee(s * 0.42, 0.58, z + (front ? -0.14 : 0.24));
      const V ankle(s * 0.43, 0.24, z + (front ? 0.06 : -0.08));
      const V ball(s * 0.44, 0.075, z + (front ? 0.16 : 0.12));
      const std::string n0 = front ? "upper_arm" : "thigh", n1 = front ? "forearm" : "shin", n2 = front ? "hand" : "foot";
      const double r0 = front ? 0.14 : 0.17;
      const int a = c.joint(n0 + x, front ? chest : hips, top);
      const int b = c.joint(n1 + x, a, knee);
      const int f = c.joint(n2 + x, b, ankle);
      c.capsule(a, knee, r0, 0.095, scales, 0.08);
      c.capsule(b, ankle, 0.095, 0.065, scales, 0.03);
      c.capsule(f, ball, 0.068, 0.058, scales, 0.03);
      for (int t = 0; t < 4; ++t) {
        const double yaw = (t - 1) * 28.0 * kDegree;
        const V d = (t < 3 ? V(s * std::sin(yaw), -0.12, std::cos(yaw)) : V(-s * 0.5, -0.12, -0.87)).normalized();
        const double len = t < 3 ? 0.26 : 0.14;
        const V p1 = ball + V(0, -0.025, 0) + 0.03 * d, p2 = p1 + 0.5 * len * d, tip = p1 + len * d;
        const std::string tn = (front ? "finger" : "toe") + std::string("_") + std::to_string(t + 1);
        const int t1 = c.joint(tn + "_1" + x, f, p1);
        const int t2 = c.joint(tn + "_2" + x, t1, p2);
        c.capsule(t1, p2, 0.05, 0.043, scales, 0.02);
        c.capsule(t2, tip, 0.04, 0.026, horn, 0.012);
      }
    }

  const JointIndex J{c.names};
  auto leg = [J](KeyPose& p, int side, bool front, double phase, double amplitude) {
    const double a = kTau * phase;
    const double swing = -amplitude * std::sin(a);
    const double lift = std::pow(std::max(0.0, std::cos(a)), 2);
    const std::string n0 = front ? "upper_arm" : "thigh", n1 = front ? "forearm" : "shin", n2 = front ? "hand" : "foot";
    set_side(p, J(n0, side), side, swing, 0, 0);
    set_side(p, J(n1, side), side, front ? -20 * lift : 35 * lift, 0, 0);
    set_side(p, J(n2, side), side, front ? 35 * lift : -30 * lift, 0, 0);
    for (int t = 1; t <= 3; ++t)
      set_side(p, J(std::string(front ? "finger_" : "toe_") + std::to_string(t) + "_1", side), side, 25 * lift, 0, 0);
  };
  auto chain = [J](KeyPose& p, const std::string& prefix, int count, const std::function<V(int)>& angle) {
    for (int i = 1; i <= count; ++i) p.euler_deg[J(prefix + std::to_string(i))] += angle(i);
  };

  // Fly: flapping wings with a lagging forearm and hand, legs tucked, tail undulating.
  c.clips.push_back({"fly", 9, 1.2, true, [=](double ph, KeyPose& p) {
    const double a = kTau * ph;
    for (int side = 0; side < 2; ++side) {
      set_side(p, J("wing_upper", side), side, 0, 8 * std::cos(a), 38 * std::sin(a));
      set_side(p, J("wing_fore", side), side, 0, 0, 18 * std::sin(a - 0.6));
      set_side(p, J("wing_hand", side), side, 0, 0, 10 * std::sin(a - 1.2));
      for (int f = 1; f <= 4; ++f)
        set_side(p, J("finger" + std::to_string(f) + "_1", side), side, 0, 3.0 * f * std::max(0.0, std::cos(a)), 0);
      set_side(p, J("thigh", side), side, 55, 0, 0);
      set_side(p, J("shin", side), side, 25, 0, 0);
      set_side(p, J("foot", side), side, 35, 0, 0);
      set_side(p, J("upper_arm", side), side, 35, 0, 0);
      set_side(p, J("forearm", side), side, -70, 0, 0);
      set_side(p, J("hand", side), side, 50, 0, 0);
    }
    chain(p, "neck", 9, [&](int) { return V(3.5 + 1.0 * std::sin(a), 0, 0); });
    p.euler_deg[J("head")] += V(-25, 0, 0);
    chain(p, "tail", 16, [&](int i) { return V(1.2 + 3.0 * std::sin(a - 0.4 * i), 1.5 * std::sin(0.5 * a - 0.3 * i), 0); });
    p.root_offset = V(0, 0.9 - 0.12 * std::sin(a), 0);
  }});
  // Walk: four-beat quadruped walk, wings held half raised and swept back, neck and tail swaying.
  c.clips.push_back({"walk", 9, 1.6, true, [=](double ph, KeyPose& p) {
    leg(p, 0, false, ph, 22);
    leg(p, 0, true, ph + 0.25, 22);
    leg(p, 1, false, ph + 0.5, 22);
    leg(p, 1, true, ph + 0.75, 22);
    const double a = kTau * ph;
    for (int side = 0; side < 2; ++side) {
      set_side(p, J("wing_upper", side), side, 0, 22, 8 + 2 * std::sin(2 * a));
      for (int f = 1; f <= 4; ++f) set_side(p, J("finger" + std::to_string(f) + "_1", side), side, 0, 6.0 * f, 0);
    }
    chain(p, "neck", 9, [&](int i) { return V(0.6 * std::sin(2 * a), 2.0 * std::sin(a - 0.2 * i), 0); });
    chain(p, "tail", 16, [&](int i) { return V(0, 3.0 * std::sin(a - 0.35 * i), 0); });
    p.euler_deg[J("hips")] += V(0, 3 * std::sin(a), 0);
    p.root_offset = V(0, 0.02 * std::cos(2 * a), 0);
  }});
  // Roar: the neck winds back, then thrusts forward with the jaw wide open and the wings spread high.
  c.clips.push_back({"roar", 8, 2.2, false, [=](double ph, KeyPose& p) {
    const double wind = smooth(ph / 0.3) * (1 - smooth((ph - 0.3) / 0.2));
    const double roar = smooth((ph - 0.3) / 0.2) * (1 - smooth((ph - 0.8) / 0.2));
    chain(p, "neck", 9, [&](int) { return V(-3.0 * wind + 3.5 * roar, 0, 0); });
    p.euler_deg[J("head")] += V(-15 * wind - 12 * roar, 0, 0);
    p.euler_deg[J("jaw")] += V(8 * wind + 38 * roar, 0, 0);
    p.euler_deg[J("chest")] += V(-6 * wind, 0, 0);
    for (int side = 0; side < 2; ++side) {
      set_side(p, J("wing_upper", side), side, 0, -5 * roar, 12 * wind + 30 * roar);
      set_side(p, J("wing_fore", side), side, 0, 0, 10 * roar);
      set_side(p, J("upper_arm", side), side, -8 * wind, 0, 0);
    }
    chain(p, "tail", 16, [&](int i) { return V(2.0 * roar * (i < 8 ? 1 : 0), 0, 0); });
  }});
  // Tail swipe: the tail winds to the right, then whips across to the left while the head looks back.
  c.clips.push_back({"tail-swipe", 8, 1.6, false, [=](double ph, KeyPose& p) {
    const double w = -smooth(ph / 0.3) + 2.2 * smooth((ph - 0.3) / 0.25) - 1.2 * smooth((ph - 0.6) / 0.4);
    chain(p, "tail", 16, [&](int i) { return V(1.0 * std::abs(w), 6.5 * w * (0.6 + 0.03 * i), 0); });
    p.euler_deg[J("hips")] += V(0, -8 * w, 0);
    p.euler_deg[J("chest")] += V(0, 6 * w, 0);
    chain(p, "neck", 9, [&](int) { return V(0, -3.5 * w, 0); });
    p.euler_deg[J("head")] += V(0, -8 * w, 0);
    for (int side = 0; side < 2; ++side) set_side(p, J("wing_upper", side), side, 0, 10, 12);
  }});
  return c;
}

}  // namespace tangible::gen
