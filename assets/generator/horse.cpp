// The horse: 29 joints (pelvis, spine, chest, neck, head, jaw, ears, tail, four legs of four segments),
// 1.55 m at the withers.
#include <cmath>

#include "creature.h"

namespace tangible::gen {
namespace {
using V = Eigen::Vector3d;
}  // namespace

Creature make_horse() {
  Creature c;
  c.name = "horse";
  c.cell = 0.019;
  c.body_triangles = 22000;
  const int coat = c.part("coat", 0.42f, 0.22f, 0.10f);
  const int mane = c.part("mane", 0.07f, 0.05f, 0.04f);
  const int hoof = c.part("hooves", 0.12f, 0.11f, 0.10f);
  const int muzzle = c.part("muzzle", 0.25f, 0.16f, 0.12f);

  const int pelvis = c.joint("pelvis", -1, V(0, 1.36, -0.55));
  const int spine = c.joint("spine", pelvis, V(0, 1.40, -0.12));
  const int chest = c.joint("chest", spine, V(0, 1.42, 0.32));
  const int neck1 = c.joint("neck1", chest, V(0, 1.52, 0.58));
  const int neck2 = c.joint("neck2", neck1, V(0, 1.72, 0.74));
  const int neck3 = c.joint("neck3", neck2, V(0, 1.92, 0.86));
  const int head = c.joint("head", neck3, V(0, 2.04, 0.95));
  const int jaw = c.joint("jaw", head, V(0, 1.92, 1.02));
  c.ellipsoid(pelvis, V(0, 1.30, -0.52), V(0.26, 0.29, 0.34), coat, 0.08);
  c.ellipsoid(spine, V(0, 1.26, -0.12), V(0.28, 0.31, 0.38), coat, 0.08);
  c.ellipsoid(chest, V(0, 1.28, 0.30), V(0.25, 0.33, 0.32), coat, 0.08);
  c.capsule(neck1, c.positions[neck2], 0.21, 0.16, coat, 0.06);
  c.capsule(neck2, c.positions[neck3], 0.16, 0.13, coat, 0.05);
  c.capsule(neck3, c.positions[head], 0.13, 0.12, coat, 0.05);
  c.segment(neck1, V(0, 1.62, 0.50), V(0, 1.82, 0.64), 0.05, 0.045, mane, 0.03);
  c.segment(neck2, V(0, 1.82, 0.64), V(0, 1.99, 0.78), 0.045, 0.04, mane, 0.03);
  c.segment(neck3, V(0, 1.99, 0.78), V(0, 2.13, 0.90), 0.04, 0.035, mane, 0.03);
  c.segment(head, V(0, 2.04, 0.95), V(0, 1.86, 1.30), 0.12, 0.085, coat, 0.05);
  c.ellipsoid(head, V(0, 1.80, 1.40), V(0.075, 0.07, 0.08), muzzle, 0.04);
  c.ellipsoid(head, V(0, 2.00, 1.03), V(0.10, 0.11, 0.12), coat, 0.04);  // cheeks
  c.capsule(jaw, V(0, 1.75, 1.33), 0.065, 0.05, muzzle, 0.02);
  for (int side = 0; side < 2; ++side) {
    const double s = side_sign(side);
    const int ear = c.joint(std::string("ear") + side_suffix(side), head, V(s * 0.07, 2.13, 0.95));
    c.capsule(ear, V(s * 0.09, 2.30, 0.93), 0.035, 0.012, coat, 0.02);
  }
  int parent = pelvis;
  const V tail[4] = {V(0, 1.40, -0.86), V(0, 1.24, -1.00), V(0, 1.00, -1.06), V(0, 0.72, -1.08)};
  const double tail_r[4] = {0.075, 0.07, 0.065, 0.035};
  for (int i = 0; i < 3; ++i) {
    parent = c.joint("tail" + std::to_string(i + 1), parent, tail[i]);
    c.capsule(parent, tail[i + 1], tail_r[i], tail_r[i + 1], i == 0 ? coat : mane, 0.03);
  }

  // Legs: front (shoulder, elbow, knee, fetlock) and hind (hip, stifle, hock, fetlock).
  for (int side = 0; side < 2; ++side) {
    const double s = side_sign(side);
    const std::string x = side_suffix(side);
    const V f[5] = {V(s * 0.17, 1.22, 0.42), V(s * 0.17, 0.96, 0.34), V(s * 0.16, 0.52, 0.37),
                    V(s * 0.16, 0.19, 0.37), V(s * 0.16, 0.035, 0.45)};
    const double fr[5] = {0.12, 0.085, 0.05, 0.045, 0.05};
    const char* fn[4] = {"upper_arm_F", "forearm_F", "cannon_F", "pastern_F"};
    int j = chest;
    for (int k = 0; k < 4; ++k) {
      j = c.joint(fn[k] + x, j, f[k]);
      c.capsule(j, f[k + 1], fr[k], fr[k + 1], coat, k == 0 ? 0.06 : 0.025);
    }
    c.ellipsoid(j, f[4] + V(0, 0.02, -0.01), V(0.062, 0.045, 0.07), hoof, 0.02);
    const V h[5] = {V(s * 0.18, 1.28, -0.55), V(s * 0.19, 0.94, -0.40), V(s * 0.17, 0.55, -0.68),
                    V(s * 0.16, 0.19, -0.62), V(s * 0.16, 0.035, -0.55)};
    const double hr[5] = {0.15, 0.10, 0.055, 0.045, 0.05};
    const char* hn[4] = {"thigh_H", "gaskin_H", "cannon_H", "pastern_H"};
    j = pelvis;
    for (int k = 0; k < 4; ++k) {
      j = c.joint(hn[k] + x, j, h[k]);
      c.capsule(j, h[k + 1], hr[k], hr[k + 1], coat, k == 0 ? 0.07 : 0.025);
    }
    c.ellipsoid(j, h[4] + V(0, 0.02, -0.01), V(0.062, 0.045, 0.07), hoof, 0.02);
  }

  const JointIndex J{c.names};
  // One leg's stride at its own phase: swing forward with folded lower joints, stance backward.
  auto leg = [J](KeyPose& p, int side, bool front, double phase, double amplitude, double fold) {
    const double a = kTau * phase;
    const double swing = -amplitude * std::sin(a);           // negative = forward
    const double lift = std::pow(std::max(0.0, std::cos(a)), 2);  // swing phase
    if (front) {
      set_side(p, J("upper_arm_F", side), side, swing, 0, 0);
      set_side(p, J("forearm_F", side), side, -0.3 * fold * lift, 0, 0);
      set_side(p, J("cannon_F", side), side, fold * lift, 0, 0);
      set_side(p, J("pastern_F", side), side, 0.5 * fold * lift - 10 * std::max(0.0, -std::cos(a)), 0, 0);
    } else {
      set_side(p, J("thigh_H", side), side, swing, 0, 0);
      set_side(p, J("gaskin_H", side), side, 0.4 * fold * lift, 0, 0);
      set_side(p, J("cannon_H", side), side, -0.6 * fold * lift, 0, 0);
      set_side(p, J("pastern_H", side), side, 0.5 * fold * lift - 10 * std::max(0.0, -std::cos(a)), 0, 0);
    }
  };
  // Walk: four-beat (left hind, left fore, right hind, right fore a quarter cycle apart).
  c.clips.push_back({"walk", 9, 1.2, true, [=](double ph, KeyPose& p) {
    leg(p, 0, false, ph, 18, 45);
    leg(p, 0, true, ph + 0.25, 18, 55);
    leg(p, 1, false, ph + 0.5, 18, 45);
    leg(p, 1, true, ph + 0.75, 18, 55);
    p.euler_deg[J("neck1")] += V(4 * std::sin(2 * kTau * ph), 0, 0);
    p.euler_deg[J("head")] += V(-3 * std::sin(2 * kTau * ph), 0, 0);
    p.euler_deg[J("tail1")] += V(-10, 8 * std::sin(kTau * ph), 0);
    p.euler_deg[J("tail2")] += V(0, 6 * std::sin(kTau * ph - 0.8), 0);
    p.root_offset = V(0, 0.015 * std::cos(2 * kTau * ph), 0);
  }});
  // Gallop: rotary four-beat with a suspension phase; the back flexes and the neck pumps.
  c.clips.push_back({"gallop", 9, 0.6, true, [=](double ph, KeyPose& p) {
    leg(p, 0, false, ph, 32, 70);
    leg(p, 1, false, ph + 0.1, 32, 70);
    leg(p, 0, true, ph + 0.45, 35, 90);
    leg(p, 1, true, ph + 0.55, 35, 90);
    const double a = kTau * ph;
    p.euler_deg[J("pelvis")] += V(5 * std::sin(a), 0, 0);
    p.euler_deg[J("spine")] += V(-4 * std::sin(a), 0, 0);
    p.euler_deg[J("neck1")] += V(-10 + 10 * std::sin(a + 1.0), 0, 0);
    p.euler_deg[J("head")] += V(8 + 6 * std::sin(a + 1.5), 0, 0);
    p.euler_deg[J("tail1")] += V(-30, 0, 0);
    p.euler_deg[J("tail2")] += V(-10 + 8 * std::sin(a), 0, 0);
    p.root_offset = V(0, 0.06 * std::sin(a + 0.5), 0);
  }});
  // Rear-up: the forehand rises on the hind legs, front legs fold, head tosses; then back down.
  c.clips.push_back({"rear-up", 9, 2.6, false, [=](double ph, KeyPose& p) {
    const double u = smooth(ph / 0.35) * (1.0 - smooth((ph - 0.75) / 0.25));
    const double kick = u * std::sin(kTau * 1.5 * std::clamp((ph - 0.3) / 0.45, 0.0, 1.0));
    p.euler_deg[J("pelvis")] += V(-42 * u, 0, 0);
    p.root_offset = V(0, 0.05 * u, -0.10 * u);
    for (int side = 0; side < 2; ++side) {
      set_side(p, J("thigh_H", side), side, 30 * u, 0, 0);
      set_side(p, J("gaskin_H", side), side, 18 * u, 0, 0);
      set_side(p, J("cannon_H", side), side, -12 * u, 0, 0);
      set_side(p, J("pastern_H", side), side, 6 * u, 0, 0);
      const double k = side == 0 ? kick : -kick;
      set_side(p, J("upper_arm_F", side), side, -55 * u - 10 * k, 0, 0);
      set_side(p, J("forearm_F", side), side, -25 * u, 0, 0);
      set_side(p, J("cannon_F", side), side, 95 * u + 15 * k, 0, 0);
      set_side(p, J("pastern_F", side), side, 40 * u, 0, 0);
    }
    p.euler_deg[J("neck1")] += V(12 * u, 0, 0);
    p.euler_deg[J("neck2")] += V(-10 * u, 0, 0);
    p.euler_deg[J("head")] += V(20 * u - 10 * std::abs(kick), 0, 0);
    p.euler_deg[J("jaw")] += V(12 * std::abs(kick), 0, 0);
    p.euler_deg[J("tail1")] += V(25 * u, 0, 0);
    p.euler_deg[J("tail2")] += V(15 * u, 0, 0);
  }});
  return c;
}

}  // namespace tangible::gen
