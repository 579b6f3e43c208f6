// The dancer: a humanoid of 22 joints, 1.8 m tall, arms in a relaxed A-pose.
#include <cmath>

#include "creature.h"

namespace tangible::gen {
namespace {
using V = Eigen::Vector3d;
}  // namespace

Creature make_dancer() {
  Creature c;
  c.name = "dancer";
  c.cell = 0.0115;
  c.body_triangles = 20000;
  const int skin = c.part("skin", 0.80f, 0.55f, 0.42f);
  const int shirt = c.part("leotard", 0.55f, 0.08f, 0.16f);
  const int tights = c.part("tights", 0.08f, 0.09f, 0.15f);
  const int shoes = c.part("shoes", 0.12f, 0.06f, 0.07f);
  const int hair = c.part("hair", 0.10f, 0.06f, 0.04f);

  const int hips = c.joint("hips", -1, V(0, 0.98, 0));
  const int spine = c.joint("spine", hips, V(0, 1.10, -0.005));
  const int spine2 = c.joint("spine2", spine, V(0, 1.24, -0.01));
  const int chest = c.joint("chest", spine2, V(0, 1.36, -0.005));
  const int neck = c.joint("neck", chest, V(0, 1.52, 0.0));
  const int head = c.joint("head", neck, V(0, 1.61, 0.01));
  c.ellipsoid(hips, V(0, 0.97, 0), V(0.165, 0.115, 0.115), tights, 0.05);
  c.ellipsoid(spine, V(0, 1.11, 0), V(0.145, 0.10, 0.095), shirt, 0.05);
  c.ellipsoid(spine2, V(0, 1.25, 0.005), V(0.155, 0.11, 0.10), shirt, 0.05);
  c.ellipsoid(chest, V(0, 1.38, 0.01), V(0.175, 0.12, 0.11), shirt, 0.05);
  c.capsule(neck, V(0, 1.63, 0.01), 0.052, 0.048, skin, 0.04);
  c.ellipsoid(head, V(0, 1.72, 0.015), V(0.085, 0.11, 0.10), skin, 0.04);
  c.ellipsoid(head, V(0, 1.68, 0.105), V(0.018, 0.025, 0.02), skin, 0.015);            // nose
  c.ellipsoid(head, V(0, 1.775, -0.02), V(0.09, 0.07, 0.095), hair, 0.02);             // hair
  c.ellipsoid(head, V(0, 1.73, -0.085), V(0.045, 0.045, 0.04), hair, 0.02);            // bun

  for (int side = 0; side < 2; ++side) {
    const double s = side_sign(side);
    const std::string x = side_suffix(side);
    const V shoulder(s * 0.175, 1.45, -0.005), elbow(s * 0.315, 1.21, -0.01), wrist(s * 0.425, 0.985, 0.015);
    const V hand_tip(s * 0.48, 0.835, 0.03);
    const int clavicle = c.joint("clavicle" + x, chest, V(s * 0.035, 1.47, 0.01));
    const int upper = c.joint("upper_arm" + x, clavicle, shoulder);
    const int fore = c.joint("forearm" + x, upper, elbow);
    const int hand = c.joint("hand" + x, fore, wrist);
    c.capsule(clavicle, shoulder, 0.05, 0.058, shirt, 0.04);
    c.capsule(upper, elbow, 0.055, 0.043, skin, 0.02);
    c.capsule(fore, wrist, 0.042, 0.031, skin, 0.02);
    c.segment(hand, wrist, V(s * 0.455, 0.90, 0.03), 0.032, 0.03, skin, 0.02);
    c.segment(hand, V(s * 0.455, 0.90, 0.03), hand_tip, 0.027, 0.018, skin, 0.02);
    c.segment(hand, wrist + V(0, -0.02, 0.03), V(s * 0.44, 0.91, 0.075), 0.015, 0.012, skin, 0.01);  // thumb

    const V hip_j(s * 0.095, 0.93, 0), knee(s * 0.105, 0.52, 0.015), ankle(s * 0.11, 0.09, -0.01);
    const V ball(s * 0.115, 0.035, 0.12), toe_tip(s * 0.12, 0.03, 0.19);
    const int thigh = c.joint("thigh" + x, hips, hip_j);
    const int shin = c.joint("shin" + x, thigh, knee);
    const int foot = c.joint("foot" + x, shin, ankle);
    const int toe = c.joint("toe" + x, foot, ball);
    c.capsule(thigh, knee, 0.085, 0.058, tights, 0.03);
    c.capsule(shin, ankle, 0.055, 0.04, tights, 0.025);
    c.segment(foot, ankle + V(0, -0.03, -0.02), ball, 0.045, 0.038, shoes, 0.03);
    c.capsule(toe, toe_tip, 0.036, 0.03, shoes, 0.02);
  }

  const JointIndex J{c.names}, Js{c.names};

  // Walk: legs swing +-25 degrees, knees bend in the swing, arms swing against the legs.
  c.clips.push_back({"walk", 9, 1.1, true, [=](double ph, KeyPose& p) {
    const double a = kTau * ph;
    for (int side = 0; side < 2; ++side) {
      const double o = side == 0 ? 0.0 : kTau / 2;
      const double swing = -25.0 * std::sin(a + o);              // negative = forward
      const double knee = 5.0 + 45.0 * std::pow(std::max(0.0, std::cos(a + o)), 2);
      set_side(p, Js("thigh", side), side, swing - 0.5 * knee * 0.3, 0, 0);
      set_side(p, Js("shin", side), side, knee, 0, 0);
      set_side(p, Js("foot", side), side, -0.4 * knee + 0.3 * swing, 0, 0);
      set_side(p, Js("upper_arm", side), side, -18.0 * std::sin(a + o + kTau / 2), 0, -8);
      set_side(p, Js("forearm", side), side, -15.0 - 10.0 * std::sin(a + o + kTau / 2), 0, 0);
    }
    p.euler_deg[J("spine")] += V(3, 6.0 * std::sin(a), 0);
    p.euler_deg[J("chest")] += V(0, 6.0 * std::sin(a), 0);
    p.euler_deg[J("hips")] += V(0, -5.0 * std::sin(a), 2.5 * std::sin(a));
    p.root_offset = V(0, 0.02 * std::cos(2 * a), 0);
  }});
  // Wave: the right arm rises overhead and the forearm waves side to side.
  c.clips.push_back({"wave", 8, 2.0, false, [=](double ph, KeyPose& p) {
    const double up = std::min(1.0, ph / 0.25) * (ph > 0.85 ? (1.0 - ph) / 0.15 : 1.0);
    const int side = 1;
    set_side(p, Js("clavicle", side), side, 0, 0, 12 * up);
    set_side(p, Js("upper_arm", side), side, -10 * up, 0, 125 * up);
    const double wave = ph > 0.25 && ph < 0.85 ? std::sin(kTau * (ph - 0.25) / 0.3) : 0.0;
    set_side(p, Js("forearm", side), side, 0, 0, up * (25 + 25 * wave));
    set_side(p, Js("hand", side), side, 0, 0, up * 10 * wave);
    p.euler_deg[J("head")] += V(-6 * up, -12 * up, 0);
    p.euler_deg[J("spine2")] += V(0, 0, 4 * up);
  }});
  // Dance: a bouncing step-touch with hip sway, torso twist and arms pumping overhead.
  c.clips.push_back({"dance", 11, 2.0, true, [=](double ph, KeyPose& p) {
    const double a = kTau * ph;
    const double bounce = 0.5 - 0.5 * std::cos(2 * a);  // two dips per cycle
    p.root_offset = V(0.06 * std::sin(a), -0.06 * bounce, 0);
    p.euler_deg[J("hips")] += V(0, 10 * std::sin(a), -6 * std::sin(a));
    p.euler_deg[J("spine")] += V(4 * bounce, -8 * std::sin(a), 4 * std::sin(a));
    p.euler_deg[J("chest")] += V(0, -8 * std::sin(a), 4 * std::sin(a));
    p.euler_deg[J("head")] += V(0, 10 * std::sin(a), -5 * std::sin(a));
    for (int side = 0; side < 2; ++side) {
      const double o = side == 0 ? 0.0 : kTau / 2;
      const double lift = 0.5 + 0.5 * std::sin(a + o);
      set_side(p, Js("thigh", side), side, -30 * bounce * (0.6 + 0.4 * lift), 0, 6 * lift);
      set_side(p, Js("shin", side), side, 50 * bounce * (0.6 + 0.4 * lift), 0, 0);
      set_side(p, Js("foot", side), side, -20 * bounce * (0.6 + 0.4 * lift), 0, -6 * lift);
      set_side(p, Js("upper_arm", side), side, -20 - 30 * lift, 0, 40 + 70 * lift);
      set_side(p, Js("forearm", side), side, -20 - 50 * (1 - lift), 0, 20 * lift);
      set_side(p, Js("hand", side), side, 0, 0, 15 * std::sin(2 * a + o));
    }
  }});
  return c;
}

}  // namespace tangible::gen
