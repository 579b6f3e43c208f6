#include "io/gltf_skeleton.h"

#include <cmath>
#include <cstdio>
#include <set>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <numbers>

#include "core/rig/transform.h"
#include "io/gltf_accessor.h"

namespace tangible::io {
namespace {

// A joint's default pose "differs" from its bind pose above these (rotation in radians; translation as a
// fraction of the bind diagonal; scale unitless): well above float round-off, well below anything visible.
constexpr double kBindRotationTolerance = 1e-3;
constexpr double kBindTranslationTolerance = 1e-4;
constexpr double kBindScaleTolerance = 1e-4;

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

Result<Eigen::Matrix4d> node_default_local(const GltfDocument& doc, int n) {
  const tinygltf::Node& node = doc.model.nodes[n];
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (node.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = node.matrix[c * 4 + r];  // glTF is column-major
    return m;
  }
  Trs trs;
  if (node.translation.size() == 3) trs.translation = Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]);
  if (node.rotation.size() == 4) {
    const Eigen::Quaterniond q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    if (q.norm() < 1e-6) return Error{doc.filename + ": nodes/" + std::to_string(n) + "/rotation is a zero quaternion"};
    trs.rotation = q.normalized();
  }
  if (node.scale.size() == 3) trs.scale = Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]);
  return trs.matrix();
}

std::string joint_name(const GltfDocument& doc, int n) {
  const std::string& name = doc.model.nodes[n].name;
  return name.empty() ? "node" + std::to_string(n) : name;
}

}  // namespace

Status import_gltf_skeleton(const GltfDocument& doc, Rig& rig, GltfRigFrames& frames) {
  const auto& m = doc.model;
  const std::string& file = doc.filename;
  const int node_count = static_cast<int>(m.nodes.size());
  // Morph mode (no skin): the nodes whose meshes have targets, and their ancestors, are the joints.
  std::set<int> morph_nodes;
  if (m.skins.empty()) {
    for (int n = 0; n < node_count; ++n) {
      const int mi = m.nodes[n].mesh;
      if (mi < 0 || mi >= static_cast<int>(m.meshes.size())) continue;
      for (const tinygltf::Primitive& p : m.meshes[mi].primitives)
        if (!p.targets.empty()) {
          morph_nodes.insert(n);
          break;
        }
    }
    if (morph_nodes.empty())
      return Error{file + ": has no skin: there is no skeleton to animate and no morph target to drive"};
  }

  frames.default_local.assign(node_count, Eigen::Matrix4d::Identity());
  frames.default_world.assign(node_count, Eigen::Matrix4d::Identity());
  for (int n = 0; n < node_count; ++n) {
    auto local = node_default_local(doc, n);
    if (!local) return Error{local.error()};
    frames.default_local[n] = local.value();
  }
  for (int n : doc.order) {
    const int p = doc.parent[n];
    frames.default_world[n] = p < 0 ? frames.default_local[n] : Eigen::Matrix4d(frames.default_world[p] * frames.default_local[n]);
  }

  // Joints: union of all skins' joints, in the parents-first node order.
  std::set<int> joint_nodes;
  for (size_t s = 0; s < m.skins.size(); ++s) {
    if (m.skins[s].joints.empty()) return Error{file + ": skins/" + std::to_string(s) + "/joints is empty"};
    for (int j : m.skins[s].joints) {
      if (j < 0 || j >= node_count)
        return Error{file + ": skins/" + std::to_string(s) + "/joints: node " + std::to_string(j) + " does not exist"};
      joint_nodes.insert(j);
    }
  }
  for (int n : morph_nodes)
    for (int a = n; a >= 0; a = doc.parent[a]) joint_nodes.insert(a);
  frames.node_joint.assign(node_count, -1);
  Skeleton& sk = rig.skeleton;
  sk = Skeleton{};
  for (int n : doc.order)
    if (joint_nodes.count(n)) {
      frames.node_joint[n] = sk.joint_count();
      sk.gltf_nodes.push_back(n);
      sk.names.push_back(joint_name(doc, n));
      sk.parents.push_back(-1);
    }
  const int nj = sk.joint_count();
  if (nj > 65535) return Error{file + ": " + std::to_string(nj) + " joints is more than Tangible supports (65535)"};

  // C per skin: the default world matrix of the lowest-numbered node that uses the skin with a mesh.
  frames.skin_space.assign(m.skins.size(), Eigen::Matrix4d::Identity());
  for (size_t s = 0; s < m.skins.size(); ++s) {
    int first = -1;
    for (int n = 0; n < node_count; ++n) {
      if (m.nodes[n].skin != static_cast<int>(s) || m.nodes[n].mesh < 0) continue;
      if (first < 0) {
        first = n;
        frames.skin_space[s] = frames.default_world[n];
      } else if ((frames.default_world[n] - frames.skin_space[s]).cwiseAbs().maxCoeff() >
                 1e-6 * std::max(1.0, frames.skin_space[s].cwiseAbs().maxCoeff())) {
        rig.report.notes.push_back("skins/" + std::to_string(s) + " is used by nodes " + std::to_string(first) + " and " +
                                   std::to_string(n) + " with different world matrices; the bind pose uses node " +
                                   std::to_string(first));
      }
    }
  }

  // World bind matrix of each joint: C * inverse(IBM) from the lowest-numbered skin that lists it.
  Matrix4dList joint_bind(nj, Eigen::Matrix4d::Identity());
  std::vector<uint8_t> have_bind(nj, 0);
  double conflict = 0.0;
  for (size_t s = 0; s < m.skins.size(); ++s) {
    const tinygltf::Skin& skin = m.skins[s];
    const std::string user = "skins/" + std::to_string(s) + "/inverseBindMatrices";
    AccessorData ibm;
    if (skin.inverseBindMatrices >= 0) {
      if (Status st = check_accessor_format(doc, skin.inverseBindMatrices, user, {TINYGLTF_TYPE_MAT4},
                                            {TINYGLTF_COMPONENT_TYPE_FLOAT});
          !st)
        return st;
      auto read = read_accessor(doc, skin.inverseBindMatrices, user);
      if (!read) return Error{read.error()};
      ibm = std::move(read.value());
      if (ibm.count < skin.joints.size())
        return Error{file + ": " + user + ": " + std::to_string(ibm.count) + " matrices for " +
                     std::to_string(skin.joints.size()) + " joints"};
    }
    Matrix4dList inv_binds(skin.joints.size(), Eigen::Matrix4d::Identity());
    for (size_t k = 0; k < skin.joints.size(); ++k) {
      if (ibm.count) {
        Eigen::Matrix4d b;
        for (int c = 0; c < 4; ++c)
          for (int r = 0; r < 4; ++r) b(r, c) = ibm.at(k, c * 4 + r);
        const Eigen::JacobiSVD<Eigen::Matrix4d> svd(b);
        const auto sv = svd.singularValues();
        if (!(sv(3) > 0.0) || sv(0) / sv(3) > 1e12)
          return Error{file + ": " + user + ": the matrix of joint node " + std::to_string(skin.joints[k]) +
                       " is singular"};
        inv_binds[k] = b.inverse();
      }
    }
    // The space the inverse bind matrices are in: C (the mesh node's world; e.g. the Quaternius and
    // FBX2glTF exports, whose vertices are in the mesh node's frame) or the scene itself (exports whose
    // vertices and inverse bind matrices are already in the scene frame while the mesh node sits under a
    // turned and scaled "Armature" node, e.g. Mixamo characters; glTF ignores a skinned mesh node's
    // transform). The one that puts more joints at their default world matrix wins; C on a tie.
    if (!frames.skin_space[s].isIdentity(0.0) && ibm.count) {
      int at_default_in_c = 0, at_default_in_scene = 0;
      for (size_t k = 0; k < skin.joints.size(); ++k) {
        const Eigen::Matrix4d& d = frames.default_world[skin.joints[k]];
        const double tol = 1e-4 * std::max(1.0, d.cwiseAbs().maxCoeff());
        at_default_in_c += (frames.skin_space[s] * inv_binds[k] - d).cwiseAbs().maxCoeff() < tol;
        at_default_in_scene += (inv_binds[k] - d).cwiseAbs().maxCoeff() < tol;
      }
      if (at_default_in_scene > at_default_in_c) {
        frames.skin_space[s] = Eigen::Matrix4d::Identity();
        rig.report.notes.push_back(
            "skins/" + std::to_string(s) + ": the inverse bind matrices are in the scene frame (they put " +
            std::to_string(at_default_in_scene) + " of " + std::to_string(skin.joints.size()) +
            " joints at their default pose there); the skinned mesh node's transform is "
            "ignored, as glTF specifies");
      }
    }
    for (size_t k = 0; k < skin.joints.size(); ++k) {
      const Eigen::Matrix4d& inv_bind = inv_binds[k];
      const int j = frames.node_joint[skin.joints[k]];
      const Eigen::Matrix4d w = frames.skin_space[s] * inv_bind;
      if (have_bind[j]) {
        conflict = std::max(conflict, (w - joint_bind[j]).cwiseAbs().maxCoeff());
      } else {
        joint_bind[j] = w;
        have_bind[j] = 1;
      }
    }
  }
  if (!morph_nodes.empty()) {  // no inverse bind matrices: the bind pose is the default pose
    for (int j = 0; j < nj; ++j) joint_bind[j] = frames.default_world[sk.gltf_nodes[j]];
    rig.report.morph_only = true;
    rig.report.notes.push_back("no skin: morph mode, a skeleton of the " + std::to_string(nj) +
                               " node(s) that carry the blend shapes and their ancestors");
  }
  if (conflict > 1e-5)
    rig.report.notes.push_back("skins disagree on the bind pose of a shared joint (by up to " + fmt("%.3g", conflict) +
                               "); the lowest-numbered skin is used");

  frames.bind_world.assign(node_count, Eigen::Matrix4d::Identity());
  for (int n : doc.order) {
    const int p = doc.parent[n];
    if (frames.node_joint[n] >= 0) frames.bind_world[n] = joint_bind[frames.node_joint[n]];
    else frames.bind_world[n] = p < 0 ? frames.default_local[n] : Eigen::Matrix4d(frames.bind_world[p] * frames.default_local[n]);
  }

  // Parents, folds, local transforms.
  sk.bind_local.resize(nj);
  sk.default_local.resize(nj);
  sk.root_parent_world.assign(nj, Eigen::Matrix4d::Identity());
  sk.deforming.assign(nj, 0);
  frames.fold.assign(nj, Eigen::Matrix4d::Identity());
  double worst_shear = 0.0;
  for (int j = 0; j < nj; ++j) {
    const int n = sk.gltf_nodes[j];
    int up = doc.parent[n];
    Eigen::Matrix4d fold = Eigen::Matrix4d::Identity();  // non-joint nodes between the parent joint and n
    while (up >= 0 && frames.node_joint[up] < 0) {
      fold = frames.default_local[up] * fold;
      up = doc.parent[up];
    }
    double shear = 0.0;
    if (up < 0) {  // root: relative to the default world of its non-joint ancestors
      const int p = doc.parent[n];
      sk.root_parent_world[j] = p < 0 ? Eigen::Matrix4d::Identity() : frames.default_world[p];
      sk.bind_local[j] = decompose(sk.root_parent_world[j].inverse() * frames.bind_world[n], &shear);
      sk.default_local[j] = decompose(frames.default_local[n]);
    } else {
      const int pj = frames.node_joint[up];
      sk.parents[j] = pj;
      frames.fold[j] = fold;
      sk.bind_local[j] = decompose(frames.bind_world[up].inverse() * frames.bind_world[n], &shear);
      sk.default_local[j] = decompose(fold * frames.default_local[n]);
    }
    worst_shear = std::max(worst_shear, shear);
  }
  if (worst_shear > 1e-4)
    rig.report.notes.push_back("a local bind matrix has shear that translation-rotation-scale cannot hold (up to " +
                               fmt("%.3g", worst_shear) + ")");

  // Bind diagonal and the bind-vs-default comparison.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  for (int j = 0; j < nj; ++j) {
    const Eigen::Vector3d p = frames.bind_world[sk.gltf_nodes[j]].block<3, 1>(0, 3);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  frames.bind_diagonal = (hi - lo).norm();
  ImportReport& report = rig.report;
  double worst_translation = 0.0;
  for (int j = 0; j < nj; ++j) {
    const double angle = quat_angle(sk.bind_local[j].rotation, sk.default_local[j].rotation);
    const double dt = (sk.bind_local[j].translation - sk.default_local[j].translation).norm();
    const double ds = (sk.bind_local[j].scale - sk.default_local[j].scale).cwiseAbs().maxCoeff();
    report.bind_vs_default_max_angle = std::max(report.bind_vs_default_max_angle, angle);
    worst_translation = std::max(worst_translation, dt);
    if (angle > kBindRotationTolerance || dt > kBindTranslationTolerance * frames.bind_diagonal || ds > kBindScaleTolerance)
      ++report.bind_vs_default_joints;
  }
  if (report.bind_vs_default_joints > 0) {
    std::string note = std::to_string(report.bind_vs_default_joints) + " of " + std::to_string(nj) +
                       " joints have a default node pose that differs from the bind pose (largest rotation " +
                       fmt("%.1f", report.bind_vs_default_max_angle * 180.0 / std::numbers::pi) + " deg, largest translation " +
                       fmt("%.3g", worst_translation) + " file units); the rest pose is the bind pose, clips play over the default pose";
    report.notes.push_back(note);
  }
  return {};
}

}  // namespace tangible::io
