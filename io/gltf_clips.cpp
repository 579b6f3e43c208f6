#include "io/gltf_clips.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "core/rig/transform.h"
#include "io/gltf_accessor.h"

namespace tangible::io {
namespace {

// A joint with non-joint nodes between it and its parent joint has local = F * TRS(t) with F fixed. When F
// is a similarity (L = k R_f), F * T(t) R(q) S(s) = T(L t + p) R(q_f q) S(k s) exactly, and the map is
// linear in the key values and tangents, so it commutes with every interpolation: the keys are mapped once.
struct FoldMap {
  Eigen::Matrix3d linear = Eigen::Matrix3d::Identity();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  double scale = 1.0;
  bool identity = true;
  bool similarity = true;
};

FoldMap fold_map(const Eigen::Matrix4d& f) {
  FoldMap out;
  out.identity = (f - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff() < 1e-12;
  if (out.identity) return out;
  out.linear = f.block<3, 3>(0, 0);
  out.offset = f.block<3, 1>(0, 3);
  const Trs trs = decompose(f);
  out.rotation = trs.rotation;
  out.scale = std::cbrt(std::abs(out.linear.determinant()));
  const Eigen::Matrix3d gram = out.linear.transpose() * out.linear;
  out.similarity = (gram - out.scale * out.scale * Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <
                   1e-6 * std::max(1.0, out.scale * out.scale);
  return out;
}

void apply_fold(const FoldMap& f, Track& track) {
  const bool cubic = track.interpolation == Interpolation::kCubicSpline;
  for (size_t k = 0; k < track.values.size(); ++k) {
    Eigen::Vector4d& v = track.values[k];
    const bool tangent = cubic && k % 3 != 1;
    switch (track.path) {
      case TrackPath::kTranslation:
        v.head<3>() = f.linear * v.head<3>() + (tangent ? Eigen::Vector3d::Zero() : f.offset);
        break;
      case TrackPath::kScale:
        v.head<3>() *= f.scale;
        break;
      case TrackPath::kRotation: {
        const Eigen::Quaterniond q = f.rotation * Eigen::Quaterniond(v.w(), v.x(), v.y(), v.z());
        v = Eigen::Vector4d(q.x(), q.y(), q.z(), q.w());
        break;
      }
    }
  }
}

Interpolation interpolation_of(const std::string& name) {
  if (name == "STEP") return Interpolation::kStep;
  if (name == "CUBICSPLINE") return Interpolation::kCubicSpline;
  return Interpolation::kLinear;
}

// A weights channel's sampler as a WeightTrack (group left to the caller): SCALAR output of #K x #T values
// (3 x for CUBICSPLINE), float or normalized integers.
Result<WeightTrack> read_weight_track(const GltfDocument& doc, const tinygltf::AnimationSampler& smp,
                                      const std::vector<double>& times, const std::string& user, int targets) {
  WeightTrack track;
  track.interpolation = interpolation_of(smp.interpolation);
  track.times = times;
  if (Status st = check_accessor_format(doc, smp.output, user, {TINYGLTF_TYPE_SCALAR},
                                        {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                         TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
                                         TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
      !st)
    return Error{st.error()};
  auto out = read_accessor(doc, smp.output, user);
  if (!out) return Error{out.error()};
  const size_t per_key = (track.interpolation == Interpolation::kCubicSpline ? 3 : 1) * size_t(targets);
  if (out->count != per_key * times.size())
    return Error{doc.filename + ": " + accessor_name(smp.output, user) + ": has " + std::to_string(out->count) +
                 " values, expected " + std::to_string(per_key * times.size()) + " for " +
                 std::to_string(times.size()) + " keys x " + std::to_string(targets) + " morph targets" +
                 (track.interpolation == Interpolation::kCubicSpline ? " x 3 (CUBICSPLINE)" : "")};
  track.values.assign(out->values.begin(), out->values.end());
  return track;
}

}  // namespace

Status import_gltf_clips(const GltfDocument& doc, const GltfRigFrames& frames, Rig& rig) {
  const auto& m = doc.model;
  const std::string& file = doc.filename;
  std::set<std::string> names;
  int ignored_weight_channels = 0;  // on nodes without a MorphGroup (skinned files only; morph mode refuses them)
  std::set<int> approximate_folds;
  std::map<int, int> group_of_node;  // glTF node -> index into rig.mesh.morphs
  for (size_t g = 0; g < rig.mesh.morphs.size(); ++g) group_of_node[rig.mesh.morphs[g].gltf_node] = static_cast<int>(g);
  for (size_t ai = 0; ai < m.animations.size(); ++ai) {
    const tinygltf::Animation& anim = m.animations[ai];
    const std::string aw = "animations/" + std::to_string(ai);
    Clip clip;
    clip.name = anim.name.empty() ? "clip" + std::to_string(ai) : anim.name;
    while (names.count(clip.name)) clip.name += "_" + std::to_string(ai);
    names.insert(clip.name);

    // Times of every sampler (also those of morph-weight channels: they count as keyframes of the clip).
    std::vector<std::vector<double>> times(anim.samplers.size());
    std::set<double> key_times;
    for (size_t si = 0; si < anim.samplers.size(); ++si) {
      const std::string user = aw + "/samplers/" + std::to_string(si) + "/input";
      const int input = anim.samplers[si].input;
      if (Status st = check_accessor_format(doc, input, user, {TINYGLTF_TYPE_SCALAR}, {TINYGLTF_COMPONENT_TYPE_FLOAT}); !st)
        return st;
      auto data = read_accessor(doc, input, user);
      if (!data) return Error{data.error()};
      if (data->count == 0) return Error{file + ": " + accessor_name(input, user) + ": has no keys"};
      times[si] = data->values;
      for (size_t k = 1; k < times[si].size(); ++k)
        if (!(times[si][k] > times[si][k - 1]))
          return Error{file + ": " + accessor_name(input, user) + ": key times are not strictly increasing at key " +
                       std::to_string(k - 1) + " (" + std::to_string(times[si][k - 1]) + " then " +
                       std::to_string(times[si][k]) + ")"};
      key_times.insert(times[si].begin(), times[si].end());  // float32 values, so equality is exact
    }

    std::map<std::pair<int, int>, size_t> track_of;  // (joint, path) -> index in clip.tracks
    std::map<int, size_t> weight_track_of;           // morph group -> index in clip.weight_tracks
    std::set<std::string> non_joint_nodes;
    for (size_t ci = 0; ci < anim.channels.size(); ++ci) {
      const tinygltf::AnimationChannel& ch = anim.channels[ci];
      const std::string cw = aw + "/channels/" + std::to_string(ci);
      TrackPath path;
      int type;
      const bool weights = ch.target_path == "weights";
      if (ch.target_path == "translation") path = TrackPath::kTranslation, type = TINYGLTF_TYPE_VEC3;
      else if (ch.target_path == "rotation") path = TrackPath::kRotation, type = TINYGLTF_TYPE_VEC4;
      else if (ch.target_path == "scale") path = TrackPath::kScale, type = TINYGLTF_TYPE_VEC3;
      else if (!weights) continue;
      if (ch.sampler < 0 || ch.sampler >= static_cast<int>(anim.samplers.size()))
        return Error{file + ": " + cw + ": sampler " + std::to_string(ch.sampler) + " does not exist"};
      if (ch.target_node < 0 || ch.target_node >= static_cast<int>(m.nodes.size()))
        return Error{file + ": " + cw + "/target: " + ch.target_path + " channel without a node"};
      if (weights) {
        const std::string user = aw + "/samplers/" + std::to_string(ch.sampler) + "/output";
        auto group = group_of_node.find(ch.target_node);
        if (group == group_of_node.end()) {
          // glTF requires a mesh with targets; in morph mode the weights are all there is to play.
          if (rig.report.morph_only)
            return Error{file + ": " + cw + "/target: a weights channel on nodes/" + std::to_string(ch.target_node) +
                         ", which has " + (m.nodes[ch.target_node].mesh < 0 ? "no mesh" : "no mesh with morph targets")};
          ++ignored_weight_channels;
          continue;
        }
        auto track = read_weight_track(doc, anim.samplers[ch.sampler], times[ch.sampler], user,
                                       static_cast<int>(rig.mesh.morphs[group->second].targets.size()));
        if (!track) return Error{track.error()};
        track->group = group->second;
        if (auto it = weight_track_of.find(group->second); it != weight_track_of.end()) {
          clip.weight_tracks[it->second] = std::move(track.value());  // invalid glTF; the later channel wins
        } else {
          weight_track_of[group->second] = clip.weight_tracks.size();
          clip.weight_tracks.push_back(std::move(track.value()));
        }
        continue;
      }
      const tinygltf::AnimationSampler& smp = anim.samplers[ch.sampler];
      Track track;
      track.path = path;
      track.interpolation = interpolation_of(smp.interpolation);
      track.times = times[ch.sampler];
      const size_t keys = track.times.size() * (track.interpolation == Interpolation::kCubicSpline ? 3 : 1);
      const std::string user = aw + "/samplers/" + std::to_string(ch.sampler) + "/output";
      if (Status st = check_accessor_format(doc, smp.output, user, {type},
                                            {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
                                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
          !st)
        return st;
      auto out = read_accessor(doc, smp.output, user);
      if (!out) return Error{out.error()};
      if (out->count != keys)
        return Error{file + ": " + accessor_name(smp.output, user) + ": has " + std::to_string(out->count) +
                     " values, expected " + std::to_string(keys) + " for " + std::to_string(track.times.size()) + " keys"};
      const int joint = frames.node_joint[ch.target_node];
      if (joint < 0) {
        const std::string& nn = m.nodes[ch.target_node].name;
        non_joint_nodes.insert(nn.empty() ? "node" + std::to_string(ch.target_node) : nn);
        continue;
      }
      track.joint = joint;
      track.values.resize(keys);
      for (size_t k = 0; k < keys; ++k) {
        Eigen::Vector4d v = Eigen::Vector4d::Zero();
        for (int c = 0; c < out->components; ++c) v[c] = out->at(k, c);
        if (path == TrackPath::kRotation && !(track.interpolation == Interpolation::kCubicSpline && k % 3 != 1)) {
          const double n = v.norm();
          if (n < 1e-12)
            return Error{file + ": " + accessor_name(smp.output, user) + ": element " + std::to_string(k) +
                         " is a zero quaternion"};
          v /= n;
        }
        track.values[k] = v;
      }
      const FoldMap fold = fold_map(frames.fold[joint]);
      if (!fold.identity) {
        apply_fold(fold, track);
        if (!fold.similarity) approximate_folds.insert(joint);
      }
      const auto key = std::make_pair(joint, static_cast<int>(path));
      if (auto it = track_of.find(key); it != track_of.end()) {
        clip.tracks[it->second] = std::move(track);  // invalid glTF; the later channel wins
      } else {
        track_of[key] = clip.tracks.size();
        clip.tracks.push_back(std::move(track));
      }
    }
    if (!non_joint_nodes.empty()) {
      std::string list;
      for (const auto& n : non_joint_nodes) list += (list.empty() ? "" : ", ") + n;
      rig.report.notes.push_back("clip \"" + clip.name + "\" animates nodes that are not joints (" + list +
                                 "); those channels are ignored");
    }
    clip.key_times.assign(key_times.begin(), key_times.end());
    clip.duration = clip.key_times.empty() ? 0.0 : clip.key_times.back();
    rig.clips.push_back(std::move(clip));
  }
  if (ignored_weight_channels > 0)
    rig.report.notes.push_back(std::to_string(ignored_weight_channels) +
                               " morph-weight channel(s) animate nodes with no blend shapes in the rig (no mesh, a "
                               "mesh without targets, or a mesh left out); they are ignored");
  for (int j : approximate_folds)
    rig.report.notes.push_back("joint \"" + rig.skeleton.names[j] +
                               "\" sits below non-joint nodes with non-uniform scale; its animation is approximated");
  return {};
}

}  // namespace tangible::io
