#include "core/reduction/reduction.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <numbers>

#include "core/reduction/bone_frames.h"
#include "core/reduction/device_objective.h"
#include "core/reduction/joint_reach.h"
#include "core/reduction/joint_assignment.h"
#include "core/reduction/local_search.h"
#include "core/reduction/node_weights.h"
#include "core/reduction/splitter_assignment.h"
#include "core/reduction/splitter_candidates.h"
#include "core/common/thread_pool.h"
#include "core/rig/transform.h"

namespace tangible {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// "J3", "S1": built by appending (GCC 12 at -O3 warns falsely on `"J" + std::to_string(n)`).
std::string part_label(char prefix, int number) {
  std::string label(1, prefix);
  label += std::to_string(number);
  return label;
}

double pose_distance(const Pose& a, const Pose& b) {
  double d = 0.0;
  for (size_t j = 0; j < a.local.size(); ++j) {
    const double x = quat_angle(a.local[j].rotation, b.local[j].rotation);
    d += x * x;
  }
  return d;
}

// Everything one reduction works on.
struct Context {
  const Rig* rig = nullptr;
  ErrorModel model;
  BoneFrames frames;
  std::vector<int> sample_index;  // into rig.samples
  DeviceObjective objective;
  std::vector<uint8_t> candidates;  // #J bones that may carry a joint
  const ReductionOptions* options = nullptr;
  int round = 0;  // for progress reports (ReductionProgress)
  double device_error = -1.0;
};

void build_context(const Rig& rig, const ReductionOptions& options, ThreadPool* pool, Context& c) {
  const Skeleton& sk = rig.skeleton;
  c.rig = &rig;
  c.options = &options;
  c.model = make_error_model(sk, node_weights(sk, rig.mesh), options.error);
  c.frames = bone_frames(sk);
  c.sample_index = select_samples(rig, options.max_samples);
  c.objective.skeleton = &sk;
  c.objective.model = &c.model;
  c.objective.fit = options.search_fit;
  c.objective.pool = pool;
  c.objective.cancel = options.cancel;
  for (int i : c.sample_index)
    c.objective.samples.push_back(
        make_sample_targets(sk, c.model, rig.samples[i].pose, c.model.attach_satellites));
  const int n = sk.joint_count();
  // Candidates: deforming, non-root bones of the device tree whose rotation moves a weighted point.
  std::vector<uint8_t> moves(n, 0);
  for (int j = n - 1; j >= 0; --j) {
    if (c.model.weight[j] > 0.0) moves[j] = 1;
    if (moves[j] && sk.parents[j] >= 0) moves[sk.parents[j]] = 1;
  }
  std::vector<int> root_of(n);
  for (int j = 0; j < n; ++j) root_of[j] = sk.parents[j] < 0 ? j : root_of[sk.parents[j]];
  c.candidates.assign(n, 0);
  for (int j = 0; j < n; ++j)
    c.candidates[j] = sk.parents[j] >= 0 && sk.deforming[j] && moves[j] && root_of[j] == c.model.device_root;
}

void report(const Context& c, const char* phase, int done, int total, double error) {
  if (c.options->progress)
    c.options->progress(ReductionProgress{done, total, error, phase, c.round, c.device_error});
}

// The device after the phases: driven bones and the splitter at each branching node.
struct Device {
  std::vector<uint8_t> driven;
  std::vector<BranchingNode> nodes;
  std::vector<SplitterCandidate> candidates;
  std::vector<int> chosen;
  double local_search_gain = 0.0;
  double joints_seconds = 0.0, splitters_seconds = 0.0, local_search_seconds = 0.0;
};

// One splitter pass on dev.driven: branching nodes, candidates, gains, the ILP. Fills dev.nodes,
// dev.candidates, dev.chosen; returns the pruned branch roots (empty: the device is complete).
Result<std::vector<int>> splitter_pass(Context& c, const Kit& kit, Device& dev) {
  const Skeleton& sk = c.rig->skeleton;
  const ReductionOptions& o = *c.options;
  dev.nodes = find_branching_nodes(sk, c.frames, dev.driven, c.model.device_root);
  dev.candidates = splitter_candidates(dev.nodes, kit, o.max_splitter_angle_deg * std::numbers::pi / 180.0);
  dev.chosen.assign(dev.nodes.size(), -1);
  if (dev.nodes.empty()) return std::vector<int>{};
  // Branch gains: the error rise when a branch's bones go rigid.
  std::vector<std::vector<uint8_t>> sets;
  std::vector<std::pair<int, int>> which;
  for (int ni = 0; ni < static_cast<int>(dev.nodes.size()); ++ni)
    for (int b = 0; b < static_cast<int>(dev.nodes[ni].branches.size()); ++b) {
      sets.push_back(dev.driven);
      for (int j : dev.nodes[ni].branch_joints[b]) sets.back()[j] = 0;
      which.push_back({ni, b});
    }
  const double base = c.objective.total(dev.driven);
  report(c, "splitters", 0, static_cast<int>(sets.size()), base);  // the phase starts
  const std::vector<double> e = c.objective.totals(sets);
  if (c.objective.cancelled()) return Error{"reduction cancelled"};
  report(c, "splitters", static_cast<int>(sets.size()), static_cast<int>(sets.size()), base);
  std::vector<std::vector<double>> gain(dev.nodes.size());
  for (size_t ni = 0; ni < dev.nodes.size(); ++ni) gain[ni].assign(dev.nodes[ni].branches.size(), 0.0);
  for (size_t i = 0; i < which.size(); ++i)
    gain[which[i].first][which[i].second] = std::max(0.0, e[i] - base);
  for (SplitterCandidate& cand : dev.candidates) {
    cand.gain = 0.0;
    for (size_t b = 0; b < cand.outlet_of_branch.size(); ++b)
      if (cand.outlet_of_branch[b] >= 0) cand.gain += gain[cand.node][b];
  }
  Result<SplitterAssignment> sa = assign_splitters(sk, dev.nodes, dev.candidates, kit, dev.driven);
  if (!sa) return Error{sa.error()};
  dev.chosen = sa->chosen;
  dev.driven = sa->driven;
  return sa->pruned;
}

// The alternation. Every round ends with a complete device (each branching has a splitter or a
// phantom): pruning is repeated until nothing is pruned. The best complete device over the rounds is
// returned, so a later round (or a bigger kit, which starts from more joints) cannot make it worse
// than an earlier one. Pruned branches are closed for the next refills; when joints are left over and
// no open bone remains, the closed branches are reopened once (their bones may come back through
// phantoms or spare splitters once the rest of the device has changed).
Result<Device> design(Context& c, const Kit& kit, bool with_splitters) {
  const Skeleton& sk = c.rig->skeleton;
  const ReductionOptions& o = *c.options;
  const int n = sk.joint_count();
  Device dev;
  dev.driven.assign(n, 0);
  std::vector<uint8_t> allowed = c.candidates;
  const auto children = sk.children();
  Device best;
  double best_error = std::numeric_limits<double>::infinity();
  bool reopened = false;
  std::vector<uint8_t> previous;
  for (int round = 0; round < std::max(1, o.max_rounds); ++round) {
    c.round = round + 1;
    // Joint phase.
    auto t0 = Clock::now();
    int have = 0, free_candidates = 0;
    for (int j = 0; j < n; ++j) have += dev.driven[j], free_candidates += allowed[j] && !dev.driven[j];
    const int want = std::min(kit.joints, have + free_candidates);
    int planned = 0;
    for (int k = have; k < want; ++k) planned += free_candidates - (k - have);
    int done = 0, last = free_candidates;
    JointAssignment ja =
        assign_joints_greedy(c.objective, dev.driven, allowed, kit.joints, [&](int step, int, double err) {
          done += last;
          last = free_candidates - step;
          report(c, "joints", done, planned, err);
        });
    if (c.objective.cancelled()) return Error{"reduction cancelled"};
    const bool added = ja.driven != dev.driven;
    dev.driven = ja.driven;
    dev.joints_seconds += seconds_since(t0);
    // Local search.
    if (o.local_search) {
      t0 = Clock::now();
      report(c, "local search", 0, 1, ja.error_after.empty() ? ja.error_start : ja.error_after.back());
      LocalSearchResult ls = local_search(c.objective, dev.driven, allowed, o.local_search_radius);
      dev.driven = ls.driven;
      dev.local_search_gain += ls.error_before - ls.error_after;
      dev.local_search_seconds += seconds_since(t0);
      report(c, "local search", ls.evaluations, ls.evaluations, ls.error_after);
      if (c.objective.cancelled()) return Error{"reduction cancelled"};
    }
    if (!with_splitters) return dev;
    if (round > 0 && !added && dev.driven == previous) break;  // the refill changed nothing
    // Splitter phase, repeated until the device is complete.
    t0 = Clock::now();
    bool pruned_any = false;
    for (;;) {
      Result<std::vector<int>> pruned = splitter_pass(c, kit, dev);
      if (!pruned) return Error{pruned.error()};
      if (pruned->empty()) break;
      pruned_any = true;
      for (int r : *pruned) {  // close the dropped branches for the next refills
        std::vector<int> stack{r};
        while (!stack.empty()) {
          const int x = stack.back();
          stack.pop_back();
          allowed[x] = 0;
          for (int y : children[x]) stack.push_back(y);
        }
      }
    }
    dev.splitters_seconds += seconds_since(t0);
    const double err = c.objective.total(dev.driven);
    if (c.objective.cancelled()) return Error{"reduction cancelled"};
    if (err < best_error * (1.0 - 1e-12) || best_error == std::numeric_limits<double>::infinity()) {
      best_error = err;
      best = dev;
    }
    c.device_error = best_error;
    previous = dev.driven;
    int count = 0, left = 0;
    for (int j = 0; j < n; ++j) count += dev.driven[j], left += allowed[j] && !dev.driven[j];
    if (count >= kit.joints && !pruned_any) break;  // complete and the kit is used up
    if (left == 0) {                                // joints left over, no open bone
      if (reopened) break;
      reopened = true;
      allowed = c.candidates;
      continue;
    }
    if (!pruned_any) break;  // the greedy stopped with bones open: more joints would not help
  }
  best.joints_seconds = dev.joints_seconds;
  best.splitters_seconds = dev.splitters_seconds;
  best.local_search_seconds = dev.local_search_seconds;
  best.local_search_gain = dev.local_search_gain;
  return best;
}

// Builds the plan's parts from the device (frames: docs/reduction.md).
void build_parts(const Context& c, const Kit& kit, const Device& dev, Plan& plan) {
  const Skeleton& sk = c.rig->skeleton;
  const BoneFrames& f = c.frames;
  const int n = sk.joint_count();
  std::vector<int> node_at(n, -1);
  for (size_t i = 0; i < dev.nodes.size(); ++i)
    if (dev.chosen[i] >= 0 && dev.candidates[dev.chosen[i]].type >= 0)
      node_at[dev.nodes[i].joint] = static_cast<int>(i);
  std::vector<int> joint_part(n, -1), splitter_part(n, -1);
  std::vector<Eigen::Quaterniond> frame;  // world bind frame of each part
  // The part (and outlet) that the thing sitting at `x`, reached from its child `from`, plugs into.
  auto feeder = [&](int from, int x, int* outlet) -> int {
    for (; x >= 0; from = x, x = sk.parents[x]) {
      if (splitter_part[x] >= 0 && from >= 0) {
        const BranchingNode& b = dev.nodes[node_at[x]];
        const SplitterCandidate& cand = dev.candidates[dev.chosen[node_at[x]]];
        const int bi =
            static_cast<int>(std::find(b.branches.begin(), b.branches.end(), from) - b.branches.begin());
        *outlet = bi < static_cast<int>(b.branches.size()) ? cand.outlet_of_branch[bi] : 0;
        return splitter_part[x];
      }
      if (joint_part[x] >= 0 && from != x) {
        *outlet = 0;
        return joint_part[x];
      }
    }
    *outlet = 0;
    return -1;
  };
  auto outlet_frame = [&](int part, int outlet) -> Eigen::Quaterniond {
    if (part < 0) return f.world[c.model.device_root];
    const PlanPart& p = plan.parts[part];
    if (p.kind == PartKind::kJoint) return frame[part];
    return frame[part] * outlet_rotation(kit.splitters[p.splitter_type], outlet);
  };
  int joints = 0, splitters = 0;
  for (int x = 0; x < n; ++x) {
    if (dev.driven[x] && sk.parents[x] >= 0) {
      PlanPart p;
      p.kind = PartKind::kJoint;
      p.label = part_label('J', ++joints);
      p.joint = x;
      p.parent = feeder(x, sk.parents[x], &p.parent_outlet);
      // For a joint: walk from its parent joint, having come from x.
      const Eigen::Quaterniond o = outlet_frame(p.parent, p.parent_outlet);
      // A joint feeding a freely oriented splitter at its own node takes the splitter's frame as its part
      // frame (F = W K^-1, so K = F^-1 W), so the splitter plugs in along +x with no turn.
      Eigen::Quaterniond part = f.part_frame(x);
      p.post = f.align[x];
      if (node_at[x] >= 0 && dev.nodes[node_at[x]].inlet_joint == x &&
          dev.nodes[node_at[x]].free_orientation) {
        const BranchingNode& b = dev.nodes[node_at[x]];
        part = (b.inlet_frame * dev.candidates[dev.chosen[node_at[x]]].orientation).normalized();
        p.post = (part.conjugate() * f.world[x]).normalized();
      }
      p.pre = (f.world[sk.parents[x]].conjugate() * o).normalized();
      p.rest_rotation = (p.pre.conjugate() * sk.bind_local[x].rotation * p.post.conjugate()).normalized();
      joint_part[x] = static_cast<int>(plan.parts.size());
      frame.push_back(part);
      plan.parts.push_back(p);
    }
    if (node_at[x] >= 0) {
      const BranchingNode& b = dev.nodes[node_at[x]];
      const SplitterCandidate& cand = dev.candidates[dev.chosen[node_at[x]]];
      PlanPart p;
      p.kind = PartKind::kSplitter;
      p.label = part_label('S', ++splitters);
      p.joint = x;
      p.splitter_type = cand.type;
      if (joint_part[x] >= 0) {
        p.parent = joint_part[x];
        p.parent_outlet = 0;
      } else {
        p.parent = feeder(x, sk.parents[x], &p.parent_outlet);
      }
      const Eigen::Quaterniond world = (b.inlet_frame * cand.orientation).normalized();
      p.orientation = (outlet_frame(p.parent, p.parent_outlet).conjugate() * world).normalized();
      splitter_part[x] = static_cast<int>(plan.parts.size());
      frame.push_back(world);
      plan.parts.push_back(p);
    }
  }
}

}  // namespace

std::vector<int> select_samples(const Rig& rig, int max_samples) {
  const int s = static_cast<int>(rig.samples.size());
  std::vector<int> out;
  if (max_samples <= 0 || s <= max_samples) {
    for (int i = 0; i < s; ++i) out.push_back(i);
    return out;
  }
  // Farthest-point selection in pose space, starting from the first sample.
  std::vector<double> dmin(s, std::numeric_limits<double>::infinity());
  std::vector<uint8_t> taken(s, 0);
  int next = 0;
  for (int k = 0; k < max_samples; ++k) {
    taken[next] = 1;
    out.push_back(next);
    int best = -1;
    for (int i = 0; i < s; ++i) {
      if (taken[i]) continue;
      dmin[i] = std::min(dmin[i], pose_distance(rig.samples[i].pose, rig.samples[next].pose));
      if (best < 0 || dmin[i] > dmin[best]) best = i;
    }
    if (best < 0) break;
    next = best;
  }
  std::sort(out.begin(), out.end());
  return out;
}

Result<Plan> reduce(const Rig& rig, const Kit& kit, const ReductionOptions& options) {
  const auto t_start = Clock::now();
  const Skeleton& sk = rig.skeleton;
  const int n = sk.joint_count();
  if (n == 0) return Error{rig.source_path + ": the rig has no joints: nothing to reduce"};
  if (rig.samples.empty())
    return Error{rig.source_path +
                 ": the rig has no sample poses (no animation clips): nothing to fit the device to"};
  if (kit.joints < 0) return Error{"kit " + kit.name + ": joints must be >= 0"};
  for (const SplitterType& t : kit.splitters)
    if (t.count < 0) return Error{"kit " + kit.name + ": splitter " + t.name + ": count must be >= 0"};
  if (Status stops = check_joint_type(kit.joint, "kit " + kit.name + ": joint"); !stops)
    return Error{stops.error()};
  for (const SamplePose& s : rig.samples)
    if (static_cast<int>(s.pose.local.size()) != n)
      return Error{rig.source_path + ": a sample pose has " + std::to_string(s.pose.local.size()) +
                   " joints, the skeleton " + std::to_string(n)};

  ThreadPool pool(options.threads);
  Context c;
  build_context(rig, options, &pool, c);
  Result<Device> dev = design(c, kit, true);
  if (!dev) return Error{dev.error()};

  Plan plan;
  plan.rig_path = rig.source_path;
  plan.kit = kit;
  plan.samples_available = static_cast<int>(rig.samples.size());
  build_parts(c, kit, *dev, plan);
  plan.local_search_gain = dev->local_search_gain;
  for (int r = 0; r < n; ++r)
    if (c.model.anchor[r] >= 0) plan.attachments.push_back({r, c.model.anchor[r]});

  // Samples: fit within the kit joint's end stops (the plan's pre and post are known only now), then the
  // checker's numbers from the device-reached rotations.
  const JointReach reach = joint_reach(plan);
  PoseFitOptions fit = options.fit;
  if (!reach.bones.empty()) fit.reach = &reach;
  const std::vector<uint8_t> none(n, 0);
  plan.samples.resize(c.sample_index.size());
  std::vector<double> pos(c.sample_index.size()), pos_rigid(pos.size()), att(pos.size()),
      att_rigid(pos.size()), rigid(pos.size());
  auto one = [&](int i) {
    const SamplePose& sp = rig.samples[c.sample_index[i]];
    PlanSample& out = plan.samples[i];
    out.clip = sp.clip;
    out.clip_name =
        sp.clip >= 0 && sp.clip < static_cast<int>(rig.clips.size()) ? rig.clips[sp.clip].name : "";
    out.time = sp.time;
    out.error = fit_pose(sk, c.model, c.objective.samples[i], dev->driven, fit, &out.local_rotations)
                    .objective;
    rigid[i] = fit_pose(sk, c.model, c.objective.samples[i], none, options.fit).objective;
    Matrix4dVector world_sample, world_dev;
    const std::vector<Eigen::Quaterniond> bind = bind_rotations(sk);
    for (int attach = 0; attach < 2; ++attach) {
      device_pose_world(sk, c.model, sp.pose, local_rotations_of(sp.pose), attach, world_sample);
      device_pose_world(sk, c.model, sp.pose, out.local_rotations, attach, world_dev);
      (attach ? att[i] : pos[i]) = position_error(c.model, world_dev, world_sample);
      device_pose_world(sk, c.model, sp.pose, bind, attach, world_dev);
      (attach ? att_rigid[i] : pos_rigid[i]) = position_error(c.model, world_dev, world_sample);
    }
    out.position_error = pos[i];
    out.device_rotations.assign(plan.parts.size(), Eigen::Quaterniond::Identity());
    for (size_t p = 0; p < plan.parts.size(); ++p) {
      const PlanPart& part = plan.parts[p];
      if (part.kind != PartKind::kJoint) continue;
      out.device_rotations[p] =
          (part.pre.conjugate() * out.local_rotations[part.joint] * part.post.conjugate()).normalized();
    }
  };
  pool.parallel_for(static_cast<int>(plan.samples.size()), one);
  auto rms = [](const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x * x;
    return v.empty() ? 0.0 : std::sqrt(s / v.size());
  };
  for (size_t i = 0; i < plan.samples.size(); ++i)
    plan.error_total += plan.samples[i].error, plan.error_rigid += rigid[i];
  plan.position_error_total = rms(pos);
  plan.position_error_rigid = rms(pos_rigid);
  plan.position_error_attached_total = rms(att);
  plan.position_error_attached_rigid = rms(att_rigid);
  plan.timings.joints_seconds = dev->joints_seconds;
  plan.timings.splitters_seconds = dev->splitters_seconds;
  plan.timings.local_search_seconds = dev->local_search_seconds;
  plan.timings.total_seconds = seconds_since(t_start);
  c.round = 0;
  c.device_error = plan.error_total;
  report(c, "done", 1, 1, plan.error_total);
  return plan;
}

Result<std::vector<CurvePoint>> error_curve(const Rig& rig, const Kit& kit, int max_joints,
                                            const ReductionOptions& options) {
  if (max_joints < 0) return Error{"max joints must be >= 0"};
  if (rig.skeleton.joint_count() == 0 || rig.samples.empty())
    return Error{rig.source_path + ": the rig has no joints or no sample poses"};
  std::vector<CurvePoint> out;
  // Joints only, branching ignored: one greedy run gives every point.
  ThreadPool pool(options.threads);
  Context c;
  build_context(rig, options, &pool, c);
  const std::vector<uint8_t> none(rig.skeleton.joint_count(), 0);
  JointAssignment ja = assign_joints_greedy(c.objective, none, c.candidates, max_joints);
  if (c.objective.cancelled()) return Error{"curve cancelled"};
  for (int k = 0; k <= max_joints; ++k) {
    Kit kk = kit;
    kk.joints = k;
    Result<Plan> plan = reduce(rig, kk, options);
    if (!plan) return Error{plan.error()};
    CurvePoint p;
    p.joints = k;
    p.error = plan->error_total;
    p.ratio = plan->error_rigid > 0 ? plan->error_total / plan->error_rigid : 0.0;
    p.position_ratio =
        plan->position_error_rigid > 0 ? plan->position_error_total / plan->position_error_rigid : 0.0;
    const double g = k == 0 ? ja.error_start : ja.error_after[std::min<size_t>(k, ja.error_after.size()) - 1];
    p.greedy_ratio = ja.error_start > 0 ? (ja.error_after.empty() && k > 0 ? 1.0 : g / ja.error_start) : 0.0;
    if (options.progress) options.progress(ReductionProgress{k, max_joints, p.error, "curve"});
    out.push_back(p);
  }
  return out;
}

}  // namespace tangible
