// DeviceSimulator, DeviceDescription, Motion and FaultSpec without a pty (in memory, simulated clock).
#include <cmath>
#include <fstream>
#include <numbers>
#include <unordered_map>

#include "plan_fixtures.h"
#include "core/device/joint_limits.h"
#include "hw/device_description.h"
#include "hw/device_simulator.h"
#include "hw/fault_spec.h"
#include "hw/host_link.h"
#include "hw/motion.h"
#include "test_support.h"

using namespace tangible;
using namespace tangible::hw;

TEST_CASE("device description: invalid plans are refused with the part named", "[hw][simulator]") {
  Plan plan = test::ten_part_plan();
  Plan p = plan;
  p.parts[3].parent = 5;  // after itself
  auto r = describe_device(p);
  REQUIRE(!r.ok());
  CHECK(r.error().find("J2") != std::string::npos);
  p = plan;
  p.parts[2].parent_outlet = 7;  // the 5-way has outlets 0..4
  CHECK(!describe_device(p).ok());
  p = plan;
  p.parts[4].parent_outlet = 0;  // J3 into the outlet J1 already uses
  r = describe_device(p);
  REQUIRE(!r.ok());
  CHECK(r.error().find("already taken") != std::string::npos);
  p = plan;
  p.parts[3].parent = 1;
  p.parts[3].parent_outlet = 0;  // J2 also on S0 outlet 0
  CHECK(!describe_device(p).ok());
  p = plan;
  p.parts[1].splitter_type = 9;
  CHECK(!describe_device(p).ok());
}

TEST_CASE("device description: phantom splitters vanish, ids are stable", "[hw][simulator]") {
  const Plan plan = test::ten_part_plan();
  auto d = describe_device(plan);
  REQUIRE(d.ok());
  REQUIRE(d->parts.size() == 10);
  CHECK(d->joint_count() == 8);
  const DevicePart& j7 = d->parts.back();
  CHECK(j7.label == "J7");
  CHECK(d->parts[j7.parent].label == "J6");  // plugged where the phantom P0 was
  CHECK(j7.port == 0);
  const DevicePart& j4 = d->parts[d->index_of(simulated_part_id(plan, 6))];
  CHECK(j4.label == "J4");
  CHECK(d->parts[j4.parent].label == "S1");
  CHECK(d->parts[1].outlet_rotations.size() == 5);
  CHECK(simulated_part_id(plan, 0) == describe_device(plan)->parts[0].id);
}

TEST_CASE("fault spec and motion parsing", "[hw][simulator]") {
  CHECK(!parse_fault_spec("corrupt").ok());
  CHECK(!parse_fault_spec("corrupt=x").ok());
  CHECK(!parse_fault_spec("drop=2").ok());
  CHECK(!parse_fault_spec("links=some").ok());
  CHECK(!parse_fault_spec("speed=fast").ok());
  CHECK_FALSE(parse_fault_spec("corrupt=1%")->link_speed);  // any load arrives at once unless asked
  CHECK(parse_fault_spec("speed=kit")->link_speed);
  CHECK(parse_fault_spec(to_string(*parse_fault_spec("drop=1%,speed=kit")))->link_speed);
  CHECK(!parse_fault_spec("colour=1").ok());
  CHECK(!parse_fault_spec("unplug-min=5,unplug-max=1").ok());
  auto f = parse_fault_spec("corrupt=1%,drop=0.02,unplug=3,links=all,seed=9");
  REQUIRE(f.ok());
  CHECK(f->corrupt == Approx(0.01));
  CHECK(f->drop == Approx(0.02));
  CHECK(f->all_links);
  CHECK(f->seed == 9);
  CHECK(parse_fault_spec("").ok());

  const Plan plan = test::ten_part_plan();
  auto d = describe_device(plan);
  REQUIRE(d.ok());
  {
    JointAngleKeys wrong;
    wrong.times = {0.0};
    wrong.poses = {std::vector<JointAngles>(3)};
    auto m = Motion::from_keys(*d, wrong);
    REQUIRE(!m.ok());
    CHECK(m.error().find("3 joints") != std::string::npos);
    CHECK(!Motion::from_keys(*d, JointAngleKeys{}).ok());
  }
  constexpr double kTenDegrees = 10.0 * std::numbers::pi / 180;
  JointAngleKeys keys;
  keys.times = {0.0, 1.0};
  keys.poses = {std::vector<JointAngles>(8), std::vector<JointAngles>(8, JointAngles{kTenDegrees, kTenDegrees, kTenDegrees, kTenDegrees})};
  auto m = Motion::from_keys(*d, keys);
  REQUIRE(m.ok());
  std::vector<JointAngles> a;
  m->evaluate(0.5, a);
  CHECK(a[0].bend_a == Approx(5.0 * std::numbers::pi / 180));
  m->evaluate(0.75, a);
  CHECK(a[0].twist2 == Approx(10.0 * std::numbers::pi / 180 * 0.84375));  // smoothstep(0.75)
  CHECK(a[1].bend_a == 0.0);                                  // the splitter
  // Samples: rotations become angles that reproduce them.
  Plan ps = plan;
  PlanSample s;
  const JointAngles want{0.3, -0.4, 0.5, 0.2};
  s.device_rotations.assign(ps.parts.size(), Eigen::Quaterniond::Identity());
  s.device_rotations[0] = joint_rotation(want);
  ps.samples = {s, s};
  auto ms = Motion::from_samples(ps, *d, 1.0);
  REQUIRE(ms.ok());
  ms->evaluate(0.0, a);
  CHECK(joint_rotation(a[0]).angularDistance(joint_rotation(want)) < 1e-6);
}

TEST_CASE("simulator: a clean device delivers every part's messages with the right parents",
          "[hw][simulator]") {
  const Plan plan = test::ten_part_plan();
  auto d = describe_device(plan);
  REQUIRE(d.ok());
  FaultSpec speed;
  speed.link_speed = true;
  DeviceSimulator sim(*d, Motion::random(*d, 1), speed);
  HostLink host;
  const auto poll = HostLink::poll_frame();
  uint64_t accepted = 0;
  // 4 s, the links at the kit's 230400 baud (speed=kit): during the boot phase (every part's TYPE and CHILD
  // every 100 ms for 1 s) the links are over-full and DATA messages may wait and be superseded in the
  // queues; from 3 s on nothing is lost.
  REQUIRE(d->link_baud == 230400);
  std::unordered_map<uint32_t, uint64_t> lost_at_3s;
  for (int step = 1; step <= 800; ++step) {
    const double t = step * 0.005;
    sim.host_write(poll.data(), poll.size());
    sim.advance_to(t);
    const auto up = sim.host_read();
    for (const Message& m : host.feed(up.data(), up.size(), t)) {
      ++accepted;
      REQUIRE(sim.created(m.bytes.data(), m.length - 7u));
    }
    host.tick(t);
    if (step == 600)
      for (const auto& [id, c] : host.decoder().parts()) lost_at_3s[id] = c.lost;
  }
  CHECK(host.decoder().totals().rejected() == 0);
  CHECK(sim.link_stats().overflowed == 0);
  const DeviceState s = host.snapshot(4.0);
  int attached = 0;
  for (const PartState& p : s.parts) {
    attached += p.attached;
    const int i = d->index_of(p.id);
    REQUIRE(i >= 0);
    CHECK(p.parent == (d->parts[i].parent < 0 ? 0u : d->parts[d->parts[i].parent].id));
    if (d->parts[i].kind == PartKind::kJoint) {
      CHECK(p.data_rate == Approx(50).margin(2));
      CHECK(p.counters.lost == lost_at_3s.at(p.id));  // nothing superseded on a clean link at this load
    } else {
      CHECK(p.child_rate == Approx(2.0 * p.type.outlets).margin(1));
      REQUIRE(p.outlet_rotations.size() == d->parts[i].outlet_rotations.size());
      const Eigen::Quaterniond q = d->parts[i].outlet_rotations.back();
      CHECK(std::abs(p.outlet_rotations.back()[0] - q.w()) < 1e-3);
    }
    CHECK(p.type_rate == Approx(2).margin(1));
  }
  CHECK(attached == 10);
  // Angles: within one sensor step of the simulator's, no older than a few polls.
  for (const PartState& p : s.parts) {
    if (!p.has_angles) continue;
    CHECK(4.0 - p.data_time < 0.03);
    const auto truth = sim.data_truth(p.id, p.data_seq);
    REQUIRE(!truth.empty());
    for (int a = 0; a < 4; ++a)
      CHECK(std::abs(tangible::wrap_angle(p.angles[a] - truth.back().sensor[a])) < 4e-4);
  }
}

TEST_CASE("simulator: faults on every link are caught by the relays", "[hw][simulator]") {
  const Plan plan = test::ten_part_plan();
  auto d = describe_device(plan);
  REQUIRE(d.ok());
  FaultSpec f;
  f.corrupt = 0.003;
  f.drop = 0.003;
  f.all_links = true;
  f.power_every = 2.0;
  f.seed = 4;
  DeviceSimulator sim(*d, Motion::random(*d, 2), f);
  HostLink host;
  const auto poll = HostLink::poll_frame();
  for (int step = 1; step <= 2000; ++step) {  // 10 s
    const double t = step * 0.005;
    sim.host_write(poll.data(), poll.size());
    sim.advance_to(t);
    const auto up = sim.host_read();
    for (const Message& m : host.feed(up.data(), up.size(), t))
      REQUIRE(sim.created(m.bytes.data(), m.length - 7u));
    host.tick(t);
  }
  uint32_t relay_rejects = 0;
  for (int i = 0; i < 10; ++i) relay_rejects += sim.part_stats(i).rejected + sim.part_stats(i).framing;
  CHECK(relay_rejects > 10);
  CHECK(sim.faults().size() >= 2);
  uint64_t restarts = 0;
  for (const auto& [id, c] : host.decoder().parts()) restarts += c.restarts;
  CHECK(restarts >= 1);  // power losses reboot parts
}

TEST_CASE("simulator: free joints plug into leaf joints and cycle through the four expressions",
          "[hw][simulator][morph]") {
  const Plan plan = test::ten_part_plan();
  auto d = describe_device(plan);
  REQUIRE(d.ok());
  DeviceDescription too_many = *d;
  CHECK_FALSE(add_free_joints(too_many, 50).ok());
  CHECK_FALSE(add_free_joints(too_many, -1).ok());
  DeviceDescription empty;
  REQUIRE(add_free_joints(empty, 1).ok());
  CHECK(empty.parts[0].parent == -1);
  CHECK_FALSE(add_free_joints(empty, 1).ok());  // the host is taken and F1 is no longer free

  REQUIRE(add_free_joints(*d, 1).ok());
  REQUIRE(d->parts.size() == 11);
  const DevicePart& f1 = d->parts.back();
  CHECK(f1.label == "F1");
  CHECK(f1.plan_index == -1);
  REQUIRE(f1.parent >= 0);
  CHECK(d->parts[f1.parent].kind == PartKind::kJoint);
  auto motion = Motion::from_samples(plan, *d, 0.5);
  REQUIRE(motion.ok());
  std::vector<JointAngles> at;
  motion->evaluate(0.5, at);  // the second key: bend a +45 degrees
  CHECK(at.back().bend_a == Approx(std::numbers::pi / 4).margin(1e-9));
  motion->evaluate(1.0, at);  // the third: bend a -45
  CHECK(at.back().bend_a == Approx(-std::numbers::pi / 4).margin(1e-9));

  // The host sees it below its leaf, and its angles.
  DeviceSimulator sim(*d, *motion, FaultSpec{});
  HostLink host;
  const auto poll = HostLink::poll_frame();
  for (int step = 1; step <= 120; ++step) {  // 0.6 s: into the second key
    const double t = step * 0.005;
    sim.host_write(poll.data(), poll.size());
    sim.advance_to(t);
    const auto up = sim.host_read();
    host.feed(up.data(), up.size(), t);
    host.tick(t);
  }
  const DeviceState s = host.snapshot(0.6);
  const PartState* free = nullptr;
  for (const PartState& p : s.parts)
    if (p.id == f1.id) free = &p;
  REQUIRE(free != nullptr);
  CHECK(free->attached);
  CHECK(free->parent == d->parts[f1.parent].id);
  REQUIRE(free->has_angles);
  const auto truth = sim.data_truth(free->id, free->data_seq);
  REQUIRE(!truth.empty());
  CHECK(std::abs(tangible::wrap_angle(free->angles[1] - truth.back().sensor[1])) < 4e-4);
  CHECK(free->angles[1] > 0.5);  // on its way to +45 degrees
}

TEST_CASE("simulator: a DIY plan's joints take only the angles a DIY joint has", "[hw][simulator][diy]") {
  constexpr double kDeg = std::numbers::pi / 180;
  Plan plan = test::ten_part_plan();
  JointType& diy = plan.kit.joint;  // assets/kits/diy.json: no twist ring 2, end stops
  diy.has_angle = {true, true, true, false};
  diy.min_angle = {-170 * kDeg, -75 * kDeg, -75 * kDeg, -JointType::kEndless};
  diy.max_angle = {170 * kDeg, 75 * kDeg, 75 * kDeg, JointType::kEndless};
  auto d = describe_device(plan);
  REQUIRE(d.ok());

  // Invalid: no time per sample; samples that do not cover the parts.
  CHECK_FALSE(Motion::from_samples(plan, *d, 0.0).ok());
  Plan short_samples = plan;
  PlanSample three;
  three.device_rotations.assign(3, Eigen::Quaterniond::Identity());
  short_samples.samples = {three};
  auto bad = Motion::from_samples(short_samples, *d, 1.0);
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().find("3 device rotations") != std::string::npos);

  // Sample 0: J0 a paper joint's rotation with both twists, J1 a bend past the stops, J2 a pure twist.
  // Sample 1: the rest. Plus a free joint, whose cycle has a twist (key 3).
  PlanSample s;
  s.device_rotations.assign(plan.parts.size(), Eigen::Quaterniond::Identity());
  s.device_rotations[0] = joint_rotation(JointAngles{0.3, -0.4, 0.5, 0.2});
  s.device_rotations[2] = Eigen::Quaterniond(Eigen::AngleAxisd(100 * kDeg, Eigen::Vector3d::UnitZ()));
  s.device_rotations[3] = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitX()));
  PlanSample rest;
  rest.device_rotations.assign(plan.parts.size(), Eigen::Quaterniond::Identity());
  plan.samples = {s, rest};
  REQUIRE(add_free_joints(*d, 1).ok());
  const double step = 0.5;
  auto motion = Motion::from_samples(plan, *d, step);
  REQUIRE(motion.ok());

  std::vector<JointAngles> at;
  // Everywhere on the loop (keys and in between): twist 2 stays 0 and every angle within its stops.
  for (double t = 0; t <= motion->duration(); t += 0.05) {
    motion->evaluate(t, at);
    REQUIRE(at.size() == d->parts.size());
    for (size_t i = 0; i < at.size(); ++i) {
      if (d->parts[i].kind != PartKind::kJoint) continue;
      INFO("t " << t << " part " << d->parts[i].label);
      CHECK(at[i].twist2 == 0.0);
      const double v[3] = {at[i].twist1, at[i].bend_a, at[i].bend_b};
      for (int a = 0; a < 3; ++a) {
        CHECK(v[a] >= diy.min_angle[a] - 1e-12);
        CHECK(v[a] <= diy.max_angle[a] + 1e-12);
      }
    }
  }
  // At the keys: the reachable rotation nearest each sample's (the same the reduction fits to).
  for (int k = 0; k < 5; ++k) {
    motion->evaluate(k * step, at);
    const PlanSample& sample = plan.samples[k % 2];
    for (size_t i = 0; i < at.size(); ++i) {
      const int pi = d->parts[i].plan_index;
      if (d->parts[i].kind != PartKind::kJoint || pi < 0) continue;
      INFO("key " << k << " part " << d->parts[i].label);
      const Eigen::Quaterniond want = reachable_joint_rotation(sample.device_rotations[pi], diy);
      CHECK(joint_rotation(at[i]).angularDistance(want) < 1e-6);
    }
  }
  motion->evaluate(0.0, at);
  CHECK(at[3].twist1 == Approx(1.0).margin(1e-9));  // J2's whole twist on ring 1
  CHECK(joint_rotation(at[0]).angularDistance(s.device_rotations[0]) < 1e-6);  // reachable: kept exactly
  motion->evaluate(3 * step, at);  // the free joint's twist key: +45 degrees, on ring 1
  CHECK(at.back().twist1 == Approx(std::numbers::pi / 4).margin(1e-9));
  CHECK(at.back().twist2 == 0.0);
}
