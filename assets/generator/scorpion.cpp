// The scorpion: 62 joints (prosoma, four mesosoma segments, five tail segments, telson and sting, two
// chelicerae, two pedipalps with pincers of two-segment fingers, eight legs of four segments), 1.1 m
// from claws to tail bend.
#include <cmath>

#include "creature.h"

namespace tangible::gen {
namespace {
using V = Eigen::Vector3d;
}  // namespace

Creature make_scorpion() {
  Creature c;
  c.name = "scorpion";
  c.cell = 0.0072;
  c.body_triangles = 25000;
  const int shell = c.part("carapace", 0.30f, 0.17f, 0.06f);
  const int legs = c.part("legs", 0.55f, 0.36f, 0.14f);
  const int claw = c.part("claws", 0.22f, 0.10f, 0.04f);
  const int sting = c.part("sting", 0.08f, 0.05f, 0.03f);

  const int body = c.joint("prosoma", -1, V(0, 0.20, 0.22));
  c.ellipsoid(body, V(0, 0.20, 0.22), V(0.105, 0.05, 0.13), shell, 0.03);
  int parent = body;
  for (int i = 0; i < 4; ++i) {
    const double z = 0.10 - 0.085 * i;
    parent = c.joint("mesosoma" + std::to_string(i + 1), parent, V(0, 0.205, z));
    c.ellipsoid(parent, V(0, 0.205, z - 0.04), V(0.115 - 0.012 * i, 0.048, 0.05), shell, 0.012);
  }
  // Metasoma (tail) rising over the back, then the telson bulb and the sting.
  const V tail[8] = {V(0, 0.215, -0.25), V(0, 0.25, -0.34), V(0, 0.32, -0.41), V(0, 0.41, -0.45),
                     V(0, 0.50, -0.44), V(0, 0.585, -0.40), V(0, 0.625, -0.33), V(0, 0.60, -0.26)};
  const double tr[8] = {0.042, 0.038, 0.035, 0.033, 0.031, 0.03, 0.012, 0.004};
  for (int i = 0; i < 7; ++i) {
    const std::string name = i < 5 ? "tail" + std::to_string(i + 1) : i == 5 ? "telson" : "aculeus";
    parent = c.joint(name, parent, tail[i]);
    if (i < 5) {
      c.capsule(parent, tail[i + 1], tr[i], tr[i + 1] * 0.92, shell, 0.008);
    } else if (i == 5) {
      c.ellipsoid(parent, V(0, 0.61, -0.37), V(0.035, 0.035, 0.05), sting, 0.012,
                  Eigen::AngleAxisd(-0.6, V::UnitX()).toRotationMatrix());
    } else {
      c.capsule(parent, V(0, 0.575, -0.25), 0.014, 0.007, sting, 0.008);
    }
  }
  for (int side = 0; side < 2; ++side) {
    const double s = side_sign(side);
    const std::string x = side_suffix(side);
    const int che = c.joint("chelicera" + x, body, V(s * 0.025, 0.2, 0.34));
    c.capsule(che, V(s * 0.025, 0.19, 0.385), 0.018, 0.012, claw, 0.01);

    // Pedipalp: trochanter, femur, patella, chela (hand), then the fixed and the movable finger.
    const V pp[5] = {V(s * 0.06, 0.205, 0.31), V(s * 0.12, 0.215, 0.36), V(s * 0.22, 0.23, 0.42),
                     V(s * 0.22, 0.225, 0.56), V(s * 0.205, 0.22, 0.68)};
    const char* pn[4] = {"trochanter", "femur_P", "patella_P", "chela"};
    const double pr[4] = {0.022, 0.02, 0.024, 0.03};
    int j = body;
    for (int k = 0; k < 4; ++k) {
      j = c.joint(std::string(pn[k]) + x, j, pp[k]);
      if (k < 3) c.capsule(j, pp[k + 1], pr[k], pr[k + 1] * 0.9, claw, 0.008);
    }
    c.ellipsoid(j, V(s * 0.215, 0.225, 0.625), V(0.058, 0.04, 0.085), claw, 0.012);
    const int chela = j;
    for (int f = 0; f < 2; ++f) {  // 0 = fixed (inner), 1 = movable (outer)
      const double dx = f == 0 ? -0.024 : 0.024;
      const V a(s * (0.215 + dx), 0.225, 0.685), b(s * (0.215 + dx * 1.05), 0.225, 0.75),
          tip(s * (0.215 + dx * 0.35), 0.225, 0.81);
      const std::string fname = f == 0 ? "finger_fixed" : "finger_movable";
      const int f1 = c.joint(fname + "1" + x, chela, a);
      c.capsule(f1, b, 0.02, 0.015, claw, 0.004);
      const int f2 = c.joint(fname + "2" + x, f1, b);
      c.capsule(f2, tip, 0.0145, 0.008, claw, 0.004);
    }
    // Walking legs: coxa, femur, tibia, tarsus; knees high, feet spread wide.
    for (int l = 0; l < 4; ++l) {
      const double z0 = 0.285 - 0.075 * l;
      const double dz = 0.09 - 0.06 * l;  // front legs reach forward, rear legs back
      const V q[5] = {V(s * 0.075, 0.185, z0), V(s * 0.13, 0.22, z0 + 0.15 * dz), V(s * 0.23, 0.27, z0 + 0.5 * dz),
                      V(s * 0.32, 0.15, z0 + 0.8 * dz), V(s * 0.37, 0.008, z0 + dz)};
      const double r[5] = {0.02, 0.017, 0.014, 0.011, 0.0085};
      const char* ln[4] = {"coxa", "femur", "tibia", "tarsus"};
      int k = body;
      for (int seg = 0; seg < 4; ++seg) {
        k = c.joint(std::string(ln[seg]) + std::to_string(l + 1) + x, k, q[seg]);
        c.capsule(k, q[seg + 1], r[seg], r[seg + 1], legs, 0.006);
      }
    }
  }

  const JointIndex J{c.names};
  auto leg_name = [](const char* seg, int l) { return std::string(seg) + std::to_string(l + 1); };
  // Walk: alternating tetrapods (L1 R2 L3 R4 against R1 L2 R3 L4): each leg sweeps back on the ground and
  // lifts as it swings forward.
  c.clips.push_back({"walk", 9, 0.9, true, [=](double ph, KeyPose& p) {
    for (int side = 0; side < 2; ++side)
      for (int l = 0; l < 4; ++l) {
        const double a = kTau * (ph + ((l + side) % 2) * 0.5);
        const double lift = std::max(0.0, std::cos(a));
        set_side(p, J(leg_name("coxa", l), side), side, 0, 16 * std::sin(a), 0);
        set_side(p, J(leg_name("femur", l), side), side, 0, 0, 18 * lift);
        set_side(p, J(leg_name("tibia", l), side), side, 0, 0, -8 * lift);
      }
    for (int i = 1; i <= 5; ++i) p.euler_deg[J("tail" + std::to_string(i))] += V(0, 2.5 * std::sin(kTau * ph - 0.5 * i), 0);
    for (int side = 0; side < 2; ++side) set_side(p, J("femur_P", side), side, 0, -4 * std::sin(kTau * ph), 0);
    p.root_offset = V(0, 0.004 * std::cos(2 * kTau * ph), 0);
  }});
  // Attack: wind the tail back, strike the sting forward over the body, grab with both pincers.
  c.clips.push_back({"attack", 9, 1.2, false, [=](double ph, KeyPose& p) {
    const double wind = smooth(ph / 0.3) * (1 - smooth((ph - 0.3) / 0.15));
    const double strike = smooth((ph - 0.35) / 0.15) * (1 - smooth((ph - 0.7) / 0.3));
    const double tail_angle = -10 * wind + 16 * strike;
    for (int i = 1; i <= 5; ++i) p.euler_deg[J("tail" + std::to_string(i))] += V(tail_angle, 0, 0);
    p.euler_deg[J("telson")] += V(25 * strike - 10 * wind, 0, 0);
    const double reach = smooth(ph / 0.4) * (1 - smooth((ph - 0.75) / 0.25));
    const double snap = smooth((ph - 0.45) / 0.1);
    for (int side = 0; side < 2; ++side) {
      set_side(p, J("femur_P", side), side, 0, -15 * reach, 8 * reach);
      set_side(p, J("patella_P", side), side, 0, -12 * reach, 0);
      set_side(p, J("finger_movable1", side), side, 0, 30 * reach * (1 - snap), 0);
      set_side(p, J("finger_fixed1", side), side, 0, -5 * reach * (1 - snap), 0);
    }
    p.root_offset = V(0, 0, 0.03 * strike);
  }});
  // Defend: claws raised open in front, tail cocked high, body low and legs braced wide.
  c.clips.push_back({"defend", 7, 1.5, false, [=](double ph, KeyPose& p) {
    const double u = smooth(ph / 0.3) * (1 - smooth((ph - 0.8) / 0.2));
    const double shake = u * std::sin(kTau * 2 * ph);
    for (int side = 0; side < 2; ++side) {
      set_side(p, J("trochanter", side), side, 0, 0, 10 * u);
      set_side(p, J("femur_P", side), side, -10 * u, -10 * u, 20 * u);
      set_side(p, J("patella_P", side), side, -15 * u, 15 * u + 5 * shake, 0);
      set_side(p, J("chela", side), side, -10 * u, 0, 0);
      set_side(p, J("finger_movable1", side), side, 0, 28 * u, 0);
      for (int l = 0; l < 4; ++l) {
        set_side(p, J(leg_name("femur", l), side), side, 0, 0, -10 * u);
        set_side(p, J(leg_name("tibia", l), side), side, 0, 0, 6 * u);
      }
    }
    for (int i = 1; i <= 5; ++i) p.euler_deg[J("tail" + std::to_string(i))] += V(-6 * u, 3 * shake, 0);
    p.euler_deg[J("telson")] += V(-15 * u, 0, 0);
    p.root_offset = V(0, -0.025 * u, -0.02 * u);
  }});
  return c;
}

}  // namespace tangible::gen
