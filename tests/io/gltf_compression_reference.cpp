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
#include "io/gltf_import.h"
#include "test_support.h"

using namespace tangible;

namespace {

constexpr const char* kGltfTransformVersion = "4.5.1";  // pinned in tests/validator/package.json

std::filesystem::path gltf_transform_module() {
  return test::source_dir() / "tests/validator/node_modules/@gltf-transform/cli";
}

bool have_node() { return std::system("command -v node >/dev/null 2>&1") == 0; }

// Runs a shell command; returns its exit status and its output (stdout and stderr).
int run(const std::string& cmd, std::string& out) {
  out.clear();
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  return pclose(pipe);
}

// `gltf-transform copy in out`, with the version pinned; fails the test when it cannot run.
void gltf_transform_copy(const std::filesystem::path& in, const std::filesystem::path& out) {
  const std::filesystem::path package = gltf_transform_module() / "package.json";
  if (!std::filesystem::exists(package))
    FAIL(gltf_transform_module().string() + " is absent (./build.sh test installs it)");
  std::ifstream pin(test::source_dir() / "tests/validator/package.json");
  REQUIRE(nlohmann::json::parse(pin)["dependencies"]["@gltf-transform/cli"] == kGltfTransformVersion);
  std::ifstream installed(package);
  REQUIRE(nlohmann::json::parse(installed)["version"] == kGltfTransformVersion);
  const std::string cmd = "node '" + (gltf_transform_module() / "bin/cli.js").string() + "' copy '" +
                          in.string() + "' '" + out.string() + "'";
  std::string output;
  const int status = run(cmd, output);
  INFO("command: " << cmd << "\noutput: " << output);
  REQUIRE(status == 0);
  REQUIRE(std::filesystem::exists(out));
}

Eigen::Vector3d vec3(const nlohmann::json& j) {
  return Eigen::Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}

// A time between two keys of the clip (the middle ones), or its end for a single key.
double mid_time(const Clip& clip) {
  const size_t k = clip.key_times.size();
  const double t = k > 1 ? 0.5 * (clip.key_times[k / 2 - 1] + clip.key_times[k / 2]) + 1e-3 : clip.duration;
  return std::stod(std::to_string(t));  // exactly as passed to gltfref
}

// Vertex v's weights as a dense row over the skeleton's joints.
Eigen::VectorXd dense_weights(const Rig& rig, int v) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.skeleton.joint_count());
  for (int k = 0; k < kMaxInfluences; ++k) w[rig.mesh.joints(v, k)] += rig.mesh.weights(v, k);
  return w;
}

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
    dev.joints = std::max(dev.joints, (world[j].block<3, 1>(0, 3) - vec3(at)).norm());
  }
  for (size_t c = 0; c < ours->clips.size(); ++c) {
    const double t = mid_time(ours->clips[c]);
    const nlohmann::json pose = test::run_gltfref({"pose", copy.string(), std::to_string(c), std::to_string(t)});
    forward_kinematics(sk, sample_clip(sk, ours->clips[c], t), world);
    for (int j = 0; j < sk.joint_count(); ++j) {
      const auto at = pose[std::to_string(sk.gltf_nodes[j])]["world_position"];
      dev.joints = std::max(dev.joints, (world[j].block<3, 1>(0, 3) - vec3(at)).norm());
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
  std::cout << compressed_name << " against gltf-transform " << kGltfTransformVersion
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
  if (!have_node()) TANGIBLE_SKIP("Node.js (node) is not installed: gltf-transform cannot run");
  SECTION("KHR_draco_mesh_compression: CesiumMan") { check_against_reference("CesiumMan_Draco/CesiumMan.gltf"); }
  SECTION("EXT_meshopt_compression: Quaternius Dragon") {
    check_against_reference("QuaterniusDragon_meshopt/Dragon.glb");
  }
}
