// The yardstick for the compressed corpus files (issue 20): an independent decoder, the pinned
// `gltf-transform copy` (tests/validator/package.json), writes an uncompressed copy of each, and Tangible's
// decode of the compressed file must agree with it.
//   - counts (joints, triangles, vertices, clips) and joint world positions (bind pose, and every clip at a
//     time between keys) against the reference reader gltfref.py's reading of the copy;
//   - per vertex (gltfref has no per-vertex output): Tangible's import of the compressed file against its
//     import of the copy, whose accessors the independent decoder wrote (draco3dgltf / meshoptimizer's JS
//     decoder): positions and skinned positions in every clip within 1e-5 of the bind diagonal, weights
//     within 1e-4 (per joint, so that the order of a vertex's influences does not matter), normals within
//     one step of their stored type (normal_tolerance).
// Skipped when the corpus or Node.js is absent; a missing or differently versioned gltf-transform, or
// gltfref, is a failure (./build.sh test installs them).
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "core/rig/clip_sampling.h"
#include "core/rig/forward_kinematics.h"
#include "core/rig/skinning.h"
#include "gltf_compression_support.h"
#include "gltf_reference.h"
#include "gltf_tools.h"
#include "io/gltf_import.h"
#include "dense_weights.h"
#include "test_support.h"

using namespace tangible;

namespace {

// `gltf-transform copy in out`, with the version pinned; fails the test when it cannot run.
void gltf_transform_copy(const std::filesystem::path& in, const std::filesystem::path& out) {
  test::gltf_transform("copy", in, out);
}


// A time between two keys of the clip (the middle ones), or its end for a single key.
double mid_time(const Clip& clip) {
  const size_t k = clip.key_times.size();
  const double t = k > 1 ? 0.5 * (clip.key_times[k / 2 - 1] + clip.key_times[k / 2]) + 1e-3 : clip.duration;
  return std::stod(std::to_string(t));  // exactly as passed to gltfref
}

using test::dense_weights;

// Unit normals of two decoders agree to one step of the type the file stores them in: meshopt's OCTAHEDRAL
// filter rounds some components differently in the WebAssembly build gltf-transform runs and in Debian's
// libmeshoptimizer 0.18 (on the Dragon: 6 of 8808 int8 components, by one step). Float normals: 1e-5.
double normal_tolerance(const std::filesystem::path& glb) {
  const nlohmann::json doc = test::split_glb_parts(test::read_file_bytes(glb)).doc;
  double tol = 1e-5;
  for (const auto& mesh : doc["meshes"])
    for (const auto& prim : mesh["primitives"]) {
      if (!prim["attributes"].contains("NORMAL")) continue;
      const int type = doc["accessors"][prim["attributes"]["NORMAL"].get<int>()]["componentType"].get<int>();
      tol = std::max(tol, type == 5120 ? 1.0 / 127 : type == 5122 ? 1.0 / 32767 : 1e-5);
    }
  return tol;
}

struct Deviations {
  double joints = 0, positions = 0, normals = 0, weights = 0, skinned = 0;  // largest, file units
};

// The checks above for one compressed corpus file; returns the largest deviations found.
Deviations check_against_reference(const std::string& compressed_name) {
  const std::filesystem::path compressed = test::corpus_dir() / "bad-inputs" / compressed_name;
  const std::filesystem::path copy =
      test::scratch_dir("compression_reference_" + compressed.stem().string()) / "copy.glb";
  gltf_transform_copy(compressed, copy);

  auto ours = io::import_gltf(compressed.string());
  INFO(compressed << ": " << (ours.ok() ? std::string("opened") : ours.error()));
  REQUIRE(ours.ok());
  auto plain = io::import_gltf(copy.string());
  INFO(copy << ": " << (plain.ok() ? std::string("opened") : plain.error()));
  REQUIRE(plain.ok());
  const Skeleton& sk = ours->skeleton;
  Deviations dev;

  // Counts and joints against the reference reader.
  const nlohmann::json info = test::run_gltfref({"info", copy.string()});
  CHECK(info["joints"].get<int>() == sk.joint_count());
  CHECK(info["triangles_meshes"].get<int>() == ours->mesh.triangle_count());
  CHECK(info["vertices"].get<int>() == ours->mesh.vertex_count());
  REQUIRE(info["clips"].size() == ours->clips.size());
  const nlohmann::json bind = test::run_gltfref({"bindpose", copy.string()});
  const double diag = bind["summary"]["bind_bbox_diagonal"].get<double>();
  REQUIRE(diag > 0);
  CHECK(std::abs(bind_diagonal(sk) - diag) < 1e-6 * diag);
  const double tol = 1e-5 * diag;
  Matrix4dVector world;
  forward_kinematics(sk, bind_pose(sk), world);
  for (int j = 0; j < sk.joint_count(); ++j) {
    const auto at = bind["joints"][std::to_string(sk.gltf_nodes[j])]["world_position"];
    dev.joints = std::max(dev.joints, (world[j].block<3, 1>(0, 3) - test::json_vec3(at)).norm());
  }
  for (size_t c = 0; c < ours->clips.size(); ++c) {
    const double t = mid_time(ours->clips[c]);
    const nlohmann::json pose = test::run_gltfref({"pose", copy.string(), std::to_string(c), std::to_string(t)});
    forward_kinematics(sk, sample_clip(sk, ours->clips[c], t), world);
    for (int j = 0; j < sk.joint_count(); ++j) {
      const auto at = pose[std::to_string(sk.gltf_nodes[j])]["world_position"];
      dev.joints = std::max(dev.joints, (world[j].block<3, 1>(0, 3) - test::json_vec3(at)).norm());
    }
  }
  CHECK(dev.joints < tol);

  // Per vertex, against the independent decoder's copy.
  REQUIRE(plain->skeleton.joint_count() == sk.joint_count());
  REQUIRE(plain->skeleton.gltf_nodes == sk.gltf_nodes);
  REQUIRE(plain->clips.size() == ours->clips.size());
  REQUIRE(plain->mesh.vertex_count() == ours->mesh.vertex_count());
  REQUIRE(plain->mesh.indices == ours->mesh.indices);
  dev.positions = (ours->mesh.positions - plain->mesh.positions).rowwise().norm().maxCoeff();
  dev.normals = (ours->mesh.normals - plain->mesh.normals).rowwise().norm().maxCoeff();
  for (int v = 0; v < ours->mesh.vertex_count(); ++v)
    dev.weights = std::max(dev.weights, (dense_weights(*ours, v) - dense_weights(*plain, v)).cwiseAbs().maxCoeff());
  CHECK(dev.positions < tol);
  const double normal_tol = normal_tolerance(copy);
  CHECK(dev.normals <= normal_tol);
  CHECK(dev.weights < 1e-4);
  Matrix4dVector bind_world, plain_bind_world, plain_world, skin, plain_skin;
  forward_kinematics(sk, bind_pose(sk), bind_world);
  forward_kinematics(plain->skeleton, bind_pose(plain->skeleton), plain_bind_world);
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> p, plain_p;
  for (size_t c = 0; c < ours->clips.size(); ++c) {
    const double t = mid_time(ours->clips[c]);
    forward_kinematics(sk, sample_clip(sk, ours->clips[c], t), world);
    forward_kinematics(plain->skeleton, sample_clip(plain->skeleton, plain->clips[c], t), plain_world);
    skinning_matrices(world, bind_world, skin);
    skinning_matrices(plain_world, plain_bind_world, plain_skin);
    linear_blend_skinning(ours->mesh, skin, p, nullptr);
    linear_blend_skinning(plain->mesh, plain_skin, plain_p, nullptr);
    // The pose moves the mesh (else this compares the bind pose again).
    CHECK((p - ours->mesh.positions).rowwise().norm().maxCoeff() > 100 * tol);
    dev.skinned = std::max(dev.skinned, double((p - plain_p).rowwise().norm().maxCoeff()));
  }
  CHECK(dev.skinned < tol);
  std::cout << compressed_name << " against the pinned gltf-transform"
            << " copy: bind diagonal " << diag << "; largest deviations: joints " << dev.joints
            << ", positions " << dev.positions << ", skinned " << dev.skinned << " (limit " << tol
            << "), normals " << dev.normals << " (limit " << normal_tol << "), weights " << dev.weights
            << " (limit 1e-4)" << std::endl;
  return dev;
}

}  // namespace

TEST_CASE("compressed corpus files decode like gltf-transform's uncompressed copy",
          "[gltf_compression][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  if (!test::have_node()) TANGIBLE_SKIP("Node.js (node) is not installed: gltf-transform cannot run");
  SECTION("KHR_draco_mesh_compression: CesiumMan") { check_against_reference("CesiumMan_Draco/CesiumMan.gltf"); }
  SECTION("EXT_meshopt_compression: Quaternius Dragon") {
    check_against_reference("QuaterniusDragon_meshopt/Dragon.glb");
  }
}
