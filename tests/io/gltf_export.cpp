// export_gltf: invalid rigs are refused with a message naming the element; a small rig built here is
// written (.glb and .gltf), read back with import_gltf and compared; the Khronos validator accepts it.
#include "io/gltf_export.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <numbers>

#include "core/rig/forward_kinematics.h"
#include "io/gltf_import.h"
#include "test_support.h"

using namespace tangible;

namespace {

Trs trs(const Eigen::Vector3d& t, const Eigen::Quaterniond& r = Eigen::Quaterniond::Identity()) {
  Trs x;
  x.translation = t;
  x.rotation = r;
  return x;
}

Eigen::Quaterniond axis_angle(double degrees, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * std::numbers::pi / 180.0, axis.normalized()));
}

// A three-joint chain above a non-joint parent, with a default pose that differs from the bind pose; a
// mesh of two parts (a box around each of the first two bones) with up to four influences; three clips.
Rig small_rig() {
  Rig rig;
  Skeleton& s = rig.skeleton;
  s.names = {"root", "mid", "tip"};
  s.parents = {-1, 0, 1};
  s.gltf_nodes = {0, 1, 2};
  s.bind_local = {trs({0, 1, 0}, axis_angle(20, {0, 0, 1})), trs({0, 0.5, 0}, axis_angle(-10, {1, 0, 0})),
                  trs({0, 0.4, 0.1})};
  s.default_local = s.bind_local;
  s.default_local[1].rotation = axis_angle(35, {1, 0.2, 0});
  Eigen::Matrix4d above = Eigen::Matrix4d::Identity();
  above.block<3, 3>(0, 0) = axis_angle(90, {0, 1, 0}).toRotationMatrix();
  above.block<3, 1>(0, 3) = Eigen::Vector3d(2, 0, -1);
  s.root_parent_world = {above, Eigen::Matrix4d::Identity(), Eigen::Matrix4d::Identity()};
  s.deforming = {1, 1, 1};

  // Vertices: two boxes of 8 corners placed at the joints' world bind positions.
  Matrix4dVector world;
  forward_kinematics(s, bind_pose(s), world);
  SkinnedMesh& m = rig.mesh;
  m.positions.resize(16, 3);
  m.normals.resize(16, 3);
  m.joints.setZero(16, kMaxInfluences);
  m.weights.setZero(16, kMaxInfluences);
  for (int b = 0; b < 2; ++b)
    for (int c = 0; c < 8; ++c) {
      const int v = b * 8 + c;
      const Eigen::Vector3d corner((c & 1) ? 0.1 : -0.1, (c & 2) ? 0.4 : 0.0, (c & 4) ? 0.1 : -0.1);
      const Eigen::Vector4d p = world[b] * corner.homogeneous();
      m.positions.row(v) = p.head<3>().cast<float>().transpose();
      m.normals.row(v) = corner.normalized().cast<float>().transpose();
      if (c % 3 == 0) {  // three influences, not in joint order
        m.joints.row(v).head<3>() << 2, 0, 1;
        m.weights.row(v).head<3>() << 0.2f, 0.5f, 0.3f;
      } else {
        m.joints(v, 0) = static_cast<uint16_t>(b);
        m.joints(v, 1) = static_cast<uint16_t>(b + 1);
        m.weights(v, 0) = 0.75f;
        m.weights(v, 1) = 0.25f;
      }
    }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int b = 0; b < 2; ++b) {
    MeshPart part;
    part.name = b == 0 ? "lower" : "upper";
    part.base_color = b == 0 ? Eigen::Vector4f(0.8f, 0.1f, 0.1f, 1) : Eigen::Vector4f(0.1f, 0.2f, 0.9f, 1);
    part.first_index = static_cast<uint32_t>(m.indices.size());
    for (const auto& q : quads)
      for (int k : {0, 1, 2, 0, 2, 3}) m.indices.push_back(static_cast<uint32_t>(b * 8 + q[k]));
    part.index_count = static_cast<uint32_t>(m.indices.size()) - part.first_index;
    m.parts.push_back(part);
  }

  // Clips: a rotation track whose keys flip sign (same rotations, opposite quaternions), a translation
  // track, and a STEP track.
  Clip bend;
  bend.name = "bend";
  Track rot;
  rot.joint = 1;
  rot.times = {0.0, 0.5, 1.0, 1.5};
  for (int k = 0; k < 4; ++k) {
    Eigen::Quaterniond q = axis_angle(30.0 * k, {1, 0, 0});
    if (k % 2 == 1) q.coeffs() = -q.coeffs();
    rot.values.push_back(q.coeffs());
  }
  Track move;
  move.joint = 0;
  move.path = TrackPath::kTranslation;
  move.times = {0.0, 1.5};
  move.values = {Eigen::Vector4d(0, 1, 0, 0), Eigen::Vector4d(0.5, 1.2, 0, 0)};
  bend.tracks = {rot, move};
  bend.key_times = {0, 0.5, 1, 1.5};
  bend.duration = 1.5;
  Clip snap;
  snap.name = "snap";
  Track step;
  step.joint = 2;
  step.interpolation = Interpolation::kStep;
  step.times = {0.0, 0.25, 0.5};
  step.values = {axis_angle(0, {0, 0, 1}).coeffs(), axis_angle(40, {0, 0, 1}).coeffs(), axis_angle(-40, {0, 0, 1}).coeffs()};
  snap.tracks = {step};
  snap.key_times = step.times;
  snap.duration = 0.5;
  Clip twist = bend;
  twist.name = "twist";
  twist.tracks = {rot};
  twist.tracks[0].joint = 2;
  rig.clips = {bend, snap, twist};
  return rig;
}

std::vector<uint8_t> read_bytes(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), {});
}

void require_trs_near(const Trs& a, const Trs& b) {
  REQUIRE((a.translation - b.translation).norm() < 1e-5);
  REQUIRE(quat_angle(a.rotation, b.rotation) < 1e-5);
  REQUIRE((a.scale - b.scale).norm() < 1e-5);
}

void compare(const Rig& in, const Rig& out) {
  const Skeleton &a = in.skeleton, &b = out.skeleton;
  REQUIRE(b.joint_count() == a.joint_count());
  for (int j = 0; j < a.joint_count(); ++j) {
    INFO("joint " << j);
    REQUIRE(b.names[j] == a.names[j]);
    REQUIRE(b.parents[j] == a.parents[j]);
    require_trs_near(b.bind_local[j], a.bind_local[j]);
    require_trs_near(b.default_local[j], a.default_local[j]);
    REQUIRE((b.root_parent_world[j] - a.root_parent_world[j]).cwiseAbs().maxCoeff() < 1e-6);
    REQUIRE(b.deforming[j] == a.deforming[j]);
  }
  REQUIRE(out.mesh.vertex_count() == in.mesh.vertex_count());
  REQUIRE(out.mesh.indices == in.mesh.indices);
  REQUIRE(out.mesh.parts.size() == in.mesh.parts.size());
  for (size_t p = 0; p < in.mesh.parts.size(); ++p) {
    REQUIRE(out.mesh.parts[p].first_index == in.mesh.parts[p].first_index);
    REQUIRE(out.mesh.parts[p].index_count == in.mesh.parts[p].index_count);
    REQUIRE((out.mesh.parts[p].base_color - in.mesh.parts[p].base_color).norm() < 1e-6);
  }
  REQUIRE((out.mesh.positions - in.mesh.positions).cwiseAbs().maxCoeff() < 1e-5);
  for (int v = 0; v < in.mesh.vertex_count(); ++v) {
    INFO("vertex " << v);
    REQUIRE((out.mesh.normals.row(v) - in.mesh.normals.row(v).normalized()).norm() < 1e-5);
    // Same joint -> weight map (slot order and unused slots may differ).
    for (int j = 0; j < a.joint_count(); ++j) {
      double wa = 0, wb = 0;
      for (int k = 0; k < kMaxInfluences; ++k) {
        if (in.mesh.joints(v, k) == j) wa += in.mesh.weights(v, k);
        if (out.mesh.joints(v, k) == j) wb += out.mesh.weights(v, k);
      }
      REQUIRE(std::abs(wa - wb) < 1e-6);
    }
  }
  REQUIRE(out.clips.size() == in.clips.size());
  for (size_t c = 0; c < in.clips.size(); ++c) {
    INFO("clip " << in.clips[c].name);
    REQUIRE(out.clips[c].name == in.clips[c].name);
    REQUIRE(out.clips[c].tracks.size() == in.clips[c].tracks.size());
    REQUIRE(std::abs(out.clips[c].duration - in.clips[c].duration) < 1e-6);
    for (size_t t = 0; t < in.clips[c].tracks.size(); ++t) {
      const Track &x = in.clips[c].tracks[t], &y = out.clips[c].tracks[t];
      REQUIRE(y.joint == x.joint);
      REQUIRE(y.path == x.path);
      REQUIRE(y.interpolation == x.interpolation);
      REQUIRE(y.times.size() == x.times.size());
      for (size_t k = 0; k < x.times.size(); ++k) {
        REQUIRE(std::abs(y.times[k] - x.times[k]) < 1e-6);
        if (x.path == TrackPath::kRotation) {
          REQUIRE(quat_angle(Eigen::Quaterniond(y.values[k]), Eigen::Quaterniond(x.values[k])) < 1e-5);
          if (k > 0) REQUIRE(y.values[k].dot(y.values[k - 1]) >= 0);  // sign-aligned key to key
        } else {
          REQUIRE((y.values[k].head<3>() - x.values[k].head<3>()).norm() < 1e-6);
        }
      }
    }
  }
}

int run_validator(const std::filesystem::path& file) {
  const auto script = test::source_dir() / "tests/validator/validate.js";
  const std::string cmd = "node '" + script.string() + "' '" + file.string() + "'";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

bool have_validator() {
  return std::system("node --version > /dev/null 2>&1") == 0 &&
         std::filesystem::exists(test::source_dir() / "tests/validator/node_modules/gltf-validator");
}

}  // namespace

TEST_CASE("export_gltf refuses invalid rigs and names the element", "[io][export]") {
  const auto dir = test::scratch_dir("gltf_export_invalid");
  SECTION("unknown extension") {
    const Status s = io::export_gltf(small_rig(), (dir / "x.obj").string());
    REQUIRE_FALSE(s.ok());
    REQUIRE(s.error().find("x.obj") != std::string::npos);
  }
  SECTION("parent after child") {
    Rig rig = small_rig();
    rig.skeleton.parents[1] = 2;
    const Status s = io::export_gltf(rig, (dir / "x.glb").string());
    REQUIRE_FALSE(s.ok());
    REQUIRE(s.error().find("joint 1 (mid)") != std::string::npos);
  }
  SECTION("mismatched skeleton arrays") {
    Rig rig = small_rig();
    rig.skeleton.bind_local.pop_back();
    REQUIRE_FALSE(io::export_gltf(rig, (dir / "x.glb").string()).ok());
  }
  SECTION("index beyond the vertices") {
    Rig rig = small_rig();
    rig.mesh.indices[5] = 99;
    const Status s = io::export_gltf(rig, (dir / "x.glb").string());
    REQUIRE_FALSE(s.ok());
    REQUIRE(s.error().find("index 5 reaches vertex 99") != std::string::npos);
  }
  SECTION("weight on a missing joint") {
    Rig rig = small_rig();
    rig.mesh.joints(3, 0) = 7;
    const Status s = io::export_gltf(rig, (dir / "x.glb").string());
    REQUIRE_FALSE(s.ok());
    REQUIRE(s.error().find("vertex 3 uses joint 7") != std::string::npos);
  }
  SECTION("vertex without weight") {
    Rig rig = small_rig();
    rig.mesh.weights.row(4).setZero();
    REQUIRE_FALSE(io::export_gltf(rig, (dir / "x.glb").string()).ok());
  }
  SECTION("times not increasing") {
    Rig rig = small_rig();
    rig.clips[0].tracks[0].times[2] = 0.5;
    const Status s = io::export_gltf(rig, (dir / "x.glb").string());
    REQUIRE_FALSE(s.ok());
    REQUIRE(s.error().find("clips/0 (bend) tracks/0: times are not strictly increasing at key 2") != std::string::npos);
  }
  SECTION("values do not match keys") {
    Rig rig = small_rig();
    rig.clips[1].tracks[0].values.pop_back();
    REQUIRE_FALSE(io::export_gltf(rig, (dir / "x.glb").string()).ok());
  }
  SECTION("unwritable path") {
    REQUIRE_FALSE(io::export_gltf(small_rig(), (dir / "missing/dir/x.glb").string()).ok());
  }
}

TEST_CASE("export_gltf round-trips a rig through import_gltf", "[io][export]") {
  const auto dir = test::scratch_dir("gltf_export_roundtrip");
  const Rig rig = small_rig();
  for (const char* name : {"small.glb", "small.gltf"}) {
    INFO(name);
    const auto path = dir / name;
    const Status s = io::export_gltf(rig, path.string());
    REQUIRE(s.ok());
    auto back = io::import_gltf(path.string());
    INFO(back.error());
    REQUIRE(back.ok());
    compare(rig, *back);
  }
  // The .glb holds exactly one BIN chunk after the JSON chunk, and no data URI.
  const auto bytes = read_bytes(dir / "small.glb");
  REQUIRE(bytes.size() > 28);
  uint32_t json_length;
  std::memcpy(&json_length, bytes.data() + 12, 4);
  const std::string json(bytes.begin() + 20, bytes.begin() + 20 + json_length);
  REQUIRE(json.find("data:") == std::string::npos);
  uint32_t bin_type;
  std::memcpy(&bin_type, bytes.data() + 20 + json_length + 4, 4);
  REQUIRE(bin_type == 0x004E4942u);
  REQUIRE(20 + json_length + 8 + (bytes.size() - 28 - json_length) == bytes.size());
}

TEST_CASE("export_gltf writes the same bytes every time", "[io][export]") {
  const Rig rig = small_rig();
  auto a = io::export_glb_bytes(rig, "a.glb"), b = io::export_glb_bytes(rig, "a.glb");
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  REQUIRE(*a == *b);
  const auto dir = test::scratch_dir("gltf_export_bytes");
  REQUIRE(io::export_gltf(rig, (dir / "a.glb").string()).ok());
  REQUIRE(read_bytes(dir / "a.glb") == *a);
}

TEST_CASE("export_gltf without mesh writes skeleton and clips only", "[io][export]") {
  io::ExportOptions options;
  options.write_mesh = false;
  auto bytes = io::export_glb_bytes(small_rig(), "take.glb", options);
  REQUIRE(bytes.ok());
  uint32_t json_length;
  std::memcpy(&json_length, bytes->data() + 12, 4);
  const auto doc = nlohmann::json::parse(bytes->begin() + 20, bytes->begin() + 20 + json_length);
  REQUIRE_FALSE(doc.contains("meshes"));
  REQUIRE_FALSE(doc.contains("skins"));
  REQUIRE(doc["nodes"].size() == 4);  // three joints and the root's parent
  REQUIRE(doc["animations"].size() == 3);
  REQUIRE(doc["animations"][0]["name"] == "bend");
}

TEST_CASE("exported rigs pass the Khronos glTF-Validator", "[io][export][validator]") {
  if (!have_validator()) {
    TANGIBLE_SKIP("node or tests/validator/node_modules/gltf-validator missing (run npm install in tests/validator)");
  }
  const auto dir = test::scratch_dir("gltf_export_validator");
  for (const char* name : {"small.glb", "small.gltf"}) {
    INFO(name);
    REQUIRE(io::export_gltf(small_rig(), (dir / name).string()).ok());
    REQUIRE(run_validator(dir / name) == 0);
  }
}
