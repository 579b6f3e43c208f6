// import_gltf with blend shapes (morph targets). First broken files (each a clear error naming the file and the
// element, or a warning and a fallback where the file is still usable), then a morph-only file built here
// (morph mode: placement of position and normal deltas, sparse targets, names, default weights, weight
// tracks, sample poses with weights), a skinned one, the writer's round trip, and the corpus files with morph
// targets, checked against values read independently from their bytes.
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <numbers>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/rig/morphing.h"
#include "gltf_morph_rig.h"
#include "gltf_test_file.h"
#include "io/gltf_export.h"
#include "io/gltf_import.h"
#include "test_support.h"

using namespace tangible;
using Catch::Matchers::Contains;
using test::TestGltf;

namespace {

// A buffer view over `values` (no accessor), for sparse accessors.
template <class T>
int mt_add_view(TestGltf& g, const std::vector<T>& values) {
  while (g.bin.size() % 4) g.bin.push_back(0);
  const size_t offset = g.bin.size();
  g.bin.resize(offset + values.size() * sizeof(T));
  std::memcpy(g.bin.data() + offset, values.data(), values.size() * sizeof(T));
  g.doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(T)}});
  return static_cast<int>(g.doc["bufferViews"].size()) - 1;
}

// Morph only, no skin. Node 0 "Face" (translation (1, 2, 3), 90 degrees about z, scale 2) instances mesh 0
// "FaceMesh", a quad in z = 0 with normals +z and two targets: 0 "Smile" (dense POSITION), 1 "Frown" (sparse
// POSITION moving vertex 2 only, no bufferView; dense NORMAL). mesh.weights (0.5, 0); extras.targetNames.
// Node 1 "Empty" has no mesh. Animation "talk": a LINEAR weights channel on node 0, keys 0, 1, 2.
// Accessors: 0 POSITION, 1 NORMAL, 2 indices, 3 target 0 POSITION, 4 target 1 POSITION (sparse), 5 target 1
// NORMAL, 6 times, 7 weights (3 keys x 2 targets).
TestGltf mt_morph_only_gltf() {
  TestGltf g;
  g.doc = {{"asset", {{"version", "2.0"}}},
           {"scene", 0},
           {"scenes", {{{"nodes", {0, 1}}}}},
           {"nodes",
            {{{"name", "Face"},
              {"mesh", 0},
              {"translation", {1.0, 2.0, 3.0}},
              {"rotation", {0.0, 0.0, 0.7071067811865476, 0.7071067811865476}},
              {"scale", {2.0, 2.0, 2.0}}},
             {{"name", "Empty"}}}},
           {"bufferViews", nlohmann::json::array()},
           {"accessors", nlohmann::json::array()}};
  g.add_accessor(std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, 5126, "VEC3", 4);
  g.doc["accessors"][0]["min"] = {0, 0, 0};
  g.doc["accessors"][0]["max"] = {1, 1, 0};
  g.add_accessor(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, 5126, "VEC3", 4);
  g.add_accessor(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, 5123, "SCALAR", 6);
  g.add_accessor(std::vector<float>{0, 0, 0.1f, 0, 0, 0.2f, 0.05f, 0, 0.3f, 0, -0.05f, 0.4f}, 5126, "VEC3", 4);
  const int sparse_indices = mt_add_view(g, std::vector<uint16_t>{2, 0});  // one index, padded
  const int sparse_values = mt_add_view(g, std::vector<float>{0, 0, 0.5f});
  g.doc["accessors"].push_back({{"componentType", 5126},
                                {"count", 4},
                                {"type", "VEC3"},
                                {"sparse",
                                 {{"count", 1},
                                  {"indices", {{"bufferView", sparse_indices}, {"componentType", 5123}}},
                                  {"values", {{"bufferView", sparse_values}}}}}});
  g.add_accessor(std::vector<float>{0.5f, 0, 0, 0.5f, 0, 0, 0.5f, 0, 0, 0.5f, 0, 0}, 5126, "VEC3", 4);
  g.add_accessor(std::vector<float>{0, 1, 2}, 5126, "SCALAR", 3);
  g.add_accessor(std::vector<float>{0, 0, 1, 0.25f, 0.5f, 1}, 5126, "SCALAR", 6);
  nlohmann::json prim;
  prim["attributes"] = {{"POSITION", 0}, {"NORMAL", 1}};
  prim["indices"] = 2;
  prim["targets"] = {{{"POSITION", 3}}, {{"POSITION", 4}, {"NORMAL", 5}}};
  g.doc["meshes"] = nlohmann::json::array({{{"name", "FaceMesh"},
                                            {"primitives", nlohmann::json::array({prim})},
                                            {"weights", {0.5, 0.0}},
                                            {"extras", {{"targetNames", {"Smile", "Frown"}}}}}});
  g.doc["animations"] = nlohmann::json::array(
      {{{"name", "talk"},
        {"samplers", nlohmann::json::array({{{"input", 6}, {"output", 7}}})},
        {"channels", nlohmann::json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}})}}});
  return g;
}

Result<Rig> mt_load(const TestGltf& g, const io::ImportOptions& options = {}) {
  return io::import_gltf_from_memory(g.gltf_bytes(), "test.gltf", options);
}

std::string mt_error_of(const Result<Rig>& r) {
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().rfind("test.gltf: ", 0) == 0);
  CHECK(r.error().find('\n') == std::string::npos);
  return r.error();
}

std::string mt_joined(const std::vector<std::string>& lines) {
  std::string all;
  for (const std::string& l : lines) all += l + "\n";
  return all;
}

// The node's world matrix of mt_morph_only_gltf: T(1, 2, 3) R_z(90) S(2).
Eigen::Matrix4d mt_face_world() {
  Eigen::Affine3d a = Eigen::Translation3d(1, 2, 3) * Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()) *
                      Eigen::Scaling(2.0);
  return a.matrix();
}

}  // namespace

TEST_CASE("import_gltf: broken morph targets and weight channels name the file and the element", "[gltf_import][morph]") {
  REQUIRE(mt_load(mt_morph_only_gltf()).ok());  // the file the cases break
  TestGltf g = mt_morph_only_gltf();
  g.doc["accessors"][3]["count"] = 3;
  CHECK_THAT(mt_error_of(mt_load(g)),
             Contains("accessors/3 (meshes/0/primitives/0/targets/0/POSITION): has 3 elements but POSITION has 4"));
  g = mt_morph_only_gltf();
  g.doc["accessors"][5]["type"] = "VEC2";
  CHECK_THAT(mt_error_of(mt_load(g)), Contains("accessors/5 (meshes/0/primitives/0/targets/1/NORMAL): must be VEC3, not VEC2"));
  g = mt_morph_only_gltf();
  g.doc["accessors"][3]["componentType"] = 5125;  // UNSIGNED_INT
  CHECK_THAT(mt_error_of(mt_load(g)), Contains("targets/0/POSITION): components must be float or byte or short, not unsigned int"));
  g = mt_morph_only_gltf();
  {  // a second primitive without the targets of the first
    nlohmann::json second = g.doc["meshes"][0]["primitives"][0];
    second.erase("targets");
    g.doc["meshes"][0]["primitives"].push_back(second);
  }
  CHECK_THAT(mt_error_of(mt_load(g)), Contains("meshes/0/primitives/1: has 0 morph targets but meshes/0/primitives/0 of "
                                               "the same mesh has 2"));
  g = mt_morph_only_gltf();
  g.doc["accessors"][7]["count"] = 5;
  CHECK_THAT(mt_error_of(mt_load(g)), Contains("accessors/7 (animations/0/samplers/0/output): has 5 values, expected 6 "
                                               "for 3 keys x 2 morph targets"));
  g = mt_morph_only_gltf();
  g.doc["animations"][0]["samplers"][0]["interpolation"] = "CUBICSPLINE";
  CHECK_THAT(mt_error_of(mt_load(g)), Contains("expected 18 for 3 keys x 2 morph targets x 3 (CUBICSPLINE)"));
  g = mt_morph_only_gltf();
  g.doc["accessors"][7]["type"] = "VEC2";
  g.doc["accessors"][7]["count"] = 3;
  CHECK_THAT(mt_error_of(mt_load(g)), Contains("animations/0/samplers/0/output): must be SCALAR, not VEC2"));
  // Morph mode: a weights channel on a node without a mesh is an error (the weights are all there is to play).
  g = mt_morph_only_gltf();
  g.doc["animations"][0]["channels"][0]["target"]["node"] = 1;
  CHECK_THAT(mt_error_of(mt_load(g)),
             Contains("animations/0/channels/0/target: a weights channel on nodes/1, which has no mesh"));
  // Neither skin nor morph targets: today's error.
  g = mt_morph_only_gltf();
  g.doc["meshes"][0]["primitives"][0].erase("targets");
  g.doc["meshes"][0].erase("weights");
  g.doc["animations"][0]["channels"][0]["target"]["path"] = "scale";
  CHECK_THAT(mt_error_of(mt_load(g)), Contains("has no skin: there is no skeleton to animate"));
}

TEST_CASE("import_gltf: targetNames or weights of the wrong length or type warn and fall back", "[gltf_import][morph]") {
  auto names_of = [](const Rig& rig) {
    std::vector<std::string> names;
    for (const MorphTarget& t : rig.mesh.morphs.at(0).targets) names.push_back(t.name);
    return names;
  };
  const std::vector<std::string> fallback = {"Face 0", "Face 1"};
  TestGltf g = mt_morph_only_gltf();
  g.doc["meshes"][0]["extras"]["targetNames"] = {"Smile"};
  auto rig = mt_load(g);
  REQUIRE(rig.ok());
  CHECK_THAT(mt_joined(rig->report.warnings),
             Contains("test.gltf: meshes/0/extras/targetNames: 1 names for 2 targets; the targets are named \"Face 0\""));
  CHECK(names_of(*rig) == fallback);
  g.doc["meshes"][0]["extras"]["targetNames"] = "Smile";
  rig = mt_load(g);
  REQUIRE(rig.ok());
  CHECK_THAT(mt_joined(rig->report.warnings), Contains("meshes/0/extras/targetNames: not an array of names for 2 targets"));
  CHECK(names_of(*rig) == fallback);
  g.doc["meshes"][0]["extras"]["targetNames"] = {"Smile", 7};
  rig = mt_load(g);
  REQUIRE(rig.ok());
  CHECK_THAT(mt_joined(rig->report.warnings),
             Contains("meshes/0/extras/targetNames/1: not a non-empty string; the target is named \"Face 1\""));
  CHECK(names_of(*rig) == std::vector<std::string>{"Smile", "Face 1"});
  g.doc["meshes"][0]["extras"]["targetNames"] = {"Smile", "Smile"};
  rig = mt_load(g);
  REQUIRE(rig.ok());
  CHECK_THAT(mt_joined(rig->report.warnings), Contains("targetNames/1: \"Smile\" names an earlier target too"));
  CHECK(names_of(*rig) == std::vector<std::string>{"Smile", "Face 1"});
  // Without extras the fallback names, without a warning.
  g = mt_morph_only_gltf();
  g.doc["meshes"][0].erase("extras");
  rig = mt_load(g);
  REQUIRE(rig.ok());
  CHECK(rig->report.warnings.empty());
  CHECK(names_of(*rig) == fallback);
  // Weights: the node's of the wrong length fall back to the mesh's, the mesh's of the wrong length to 0.
  g = mt_morph_only_gltf();
  g.doc["nodes"][0]["weights"] = {1.0};
  rig = mt_load(g);
  REQUIRE(rig.ok());
  CHECK_THAT(mt_joined(rig->report.warnings), Contains("test.gltf: nodes/0/weights: 1 weights for 2 targets; not used"));
  CHECK(rig->mesh.morphs[0].default_weights == std::vector<float>{0.5f, 0.0f});
  g.doc["meshes"][0]["weights"] = {1.0, 1.0, 1.0};
  rig = mt_load(g);
  REQUIRE(rig.ok());
  CHECK_THAT(mt_joined(rig->report.warnings), Contains("meshes/0/weights: 3 weights for 2 targets; not used"));
  CHECK(rig->mesh.morphs[0].default_weights == std::vector<float>{0.0f, 0.0f});
}

TEST_CASE("import_gltf: a morph-only file opens in morph mode, deltas placed like the vertices", "[gltf_import][morph]") {
  const TestGltf g = mt_morph_only_gltf();
  auto rig = mt_load(g);
  INFO(rig.error());
  REQUIRE(rig.ok());
  CHECK(rig->report.morph_only);
  CHECK_THAT(mt_joined(rig->report.notes), Contains("2 blend shapes on mesh Face"));
  CHECK_THAT(mt_joined(rig->report.notes), Contains("no skin: morph mode"));
  // The skeleton: the one node that carries the morphed mesh, bound where it stands; the mesh rigid on it.
  REQUIRE(rig->skeleton.joint_count() == 1);
  CHECK(rig->skeleton.names[0] == "Face");
  CHECK(rig->skeleton.gltf_nodes[0] == 0);
  CHECK(rig->skeleton.deforming[0] == 1);
  CHECK(rig->report.rigid_mesh_vertices == 4);
  const SkinnedMesh& m = rig->mesh;
  REQUIRE(m.vertex_count() == 4);
  for (int v = 0; v < 4; ++v) CHECK(m.weights(v, 0) == 1.0f);
  REQUIRE(m.morphs.size() == 1);
  const MorphGroup& group = m.morphs[0];
  CHECK(group.name == "Face");
  CHECK(group.gltf_node == 0);
  CHECK(group.first_vertex == 0);
  CHECK(group.vertex_count == 4);
  REQUIRE(group.targets.size() == 2);
  CHECK(group.targets[0].name == "Smile");
  CHECK(group.targets[1].name == "Frown");
  CHECK(group.default_weights == std::vector<float>{0.5f, 0.0f});
  CHECK(group.targets[0].normal_deltas.rows() == 0);
  CHECK(group.targets[1].normal_deltas.rows() == 4);

  // Morphed in world bind space = the node's world matrix applied to the file's morphed vertices.
  const Eigen::Matrix4d world = mt_face_world();
  const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const float d0[4][3] = {{0, 0, 0.1f}, {0, 0, 0.2f}, {0.05f, 0, 0.3f}, {0, -0.05f, 0.4f}};
  const float d1[4][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0.5f}, {0, 0, 0}};  // sparse: vertex 2 only
  for (const std::vector<float>& w : {std::vector<float>{1, 0}, std::vector<float>{0, 1}, std::vector<float>{0.3f, 0.6f}}) {
    INFO("weights " << w[0] << ", " << w[1]);
    VertexRows3f positions, normals;
    morph_bind_vertices(m, w, positions, &normals);
    for (int v = 0; v < 4; ++v) {
      Eigen::Vector3d local(p[v][0], p[v][1], p[v][2]);
      for (int c = 0; c < 3; ++c) local[c] += w[0] * d0[v][c] + w[1] * d1[v][c];
      const Eigen::Vector3d expected = (world * local.homogeneous()).head<3>();
      CHECK((positions.row(v).transpose().cast<double>() - expected).norm() < 1e-5);
      // Normal (0, 0, 1) + w1 (0.5, 0, 0), rotated 90 degrees about z (the uniform scale drops out).
      const Eigen::Vector3d n = Eigen::Vector3d(0, 0.5 * w[1], 1).normalized();
      CHECK((normals.row(v).transpose().cast<double>() - n).norm() < 1e-5);
    }
  }
  // node.weights wins over mesh.weights.
  TestGltf with_node_weights = g;
  with_node_weights.doc["nodes"][0]["weights"] = {0.25, 1.0};
  auto node_weights = mt_load(with_node_weights);
  REQUIRE(node_weights.ok());
  CHECK(node_weights->mesh.morphs[0].default_weights == std::vector<float>{0.25f, 1.0f});

  // The clip: one weight track, sampled by the spec's LINEAR interpolation; sample poses carry the weights
  // and are all kept though the node never moves (they differ only in weights).
  REQUIRE(rig->clips.size() == 1);
  const Clip& clip = rig->clips[0];
  CHECK(clip.name == "talk");
  CHECK(clip.tracks.empty());
  REQUIRE(clip.weight_tracks.size() == 1);
  CHECK(clip.weight_tracks[0].group == 0);
  CHECK(clip.key_times == std::vector<double>{0, 1, 2});
  CHECK(clip.duration == 2.0);
  std::vector<float> w;
  sample_clip_weights(m.morphs, clip, 0.5, w);
  REQUIRE(w.size() == 2);
  CHECK(w[0] == Approx(0.5).margin(1e-6));
  CHECK(w[1] == Approx(0.125).margin(1e-6));
  sample_clip_weights(m.morphs, clip, 1.5, w);
  CHECK(w[0] == Approx(0.75).margin(1e-6));
  CHECK(w[1] == Approx(0.625).margin(1e-6));
  REQUIRE(rig->samples.size() == 3);
  CHECK(rig->report.dropped_duplicate_poses == 0);
  const std::vector<std::vector<float>> at_keys = {{0, 0}, {1, 0.25f}, {0.5f, 1}};
  for (size_t s = 0; s < 3; ++s) CHECK(rig->samples[s].pose.weights == at_keys[s]);
  // Two keys with the same weights are one pose.
  TestGltf same = g;
  std::memcpy(same.bin.data() + same.doc["bufferViews"][same.doc["accessors"][7]["bufferView"].get<int>()]["byteOffset"].get<size_t>() + 8,
              std::vector<float>{0, 0}.data(), 8);
  auto dup = mt_load(same);
  REQUIRE(dup.ok());
  CHECK(dup->samples.size() == 2);
  CHECK(dup->report.dropped_duplicate_poses == 1);

  // Without the mesh: the same groups (no vertices), clips and samples.
  io::ImportOptions light;
  light.load_mesh = false;
  auto no_mesh = mt_load(g, light);
  REQUIRE(no_mesh.ok());
  CHECK(no_mesh->mesh.vertex_count() == 0);
  REQUIRE(no_mesh->mesh.morphs.size() == 1);
  CHECK(no_mesh->mesh.morphs[0].vertex_count == 0);
  CHECK(no_mesh->mesh.morphs[0].targets.size() == 2);
  CHECK(no_mesh->mesh.morphs[0].targets[1].position_deltas.rows() == 0);
  REQUIRE(no_mesh->samples.size() == rig->samples.size());
  for (size_t s = 0; s < rig->samples.size(); ++s) CHECK(no_mesh->samples[s].pose.weights == rig->samples[s].pose.weights);
}

TEST_CASE("import_gltf: morph targets of a skinned mesh, and weights channels it cannot use", "[gltf_import][morph]") {
  TestGltf g = test::make_test_gltf();  // skinned quad, node 0 "body" (identity); accessors 0..7
  const int t0 = g.add_accessor(std::vector<float>{0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0, 4}, 5126, "VEC3", 4);
  g.doc["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", t0}}};
  const int out = g.add_accessor(std::vector<float>{0, 1}, 5126, "SCALAR", 2);
  g.doc["animations"][0]["samplers"].push_back({{"input", 5}, {"output", out}});
  g.doc["animations"][0]["channels"].push_back({{"sampler", 2}, {"target", {{"node", 0}, {"path", "weights"}}}});
  auto rig = mt_load(g);
  INFO(rig.error());
  REQUIRE(rig.ok());
  CHECK_FALSE(rig->report.morph_only);
  CHECK(rig->skeleton.joint_count() == 3);  // the skin's joints, no more
  REQUIRE(rig->mesh.morphs.size() == 1);
  const MorphGroup& group = rig->mesh.morphs[0];
  CHECK(group.name == "body");
  REQUIRE(group.targets.size() == 1);
  CHECK(group.targets[0].name == "body 0");
  for (int v = 0; v < 4; ++v) CHECK(group.targets[0].position_deltas.row(v) == Eigen::RowVector3f(0, 0, float(v + 1)));
  REQUIRE(rig->clips[0].weight_tracks.size() == 1);
  CHECK(rig->clips[0].tracks.size() == 2);
  // At t = 1 the knee has turned (the pose) and the weight is 1: both in the sample pose.
  REQUIRE(rig->samples.size() == 2);
  CHECK(rig->samples[1].pose.weights == std::vector<float>{1.0f});
  // In a skinned file a weights channel on a node without targets is noted and ignored, not an error.
  g.doc["animations"][0]["channels"][2]["target"]["node"] = 1;
  rig = mt_load(g);
  REQUIRE(rig.ok());
  CHECK(rig->clips[0].weight_tracks.empty());
  CHECK_THAT(mt_joined(rig->report.notes), Contains("1 morph-weight channel(s) animate nodes with no blend shapes in the "
                                                    "rig (no mesh, a mesh without targets, or a mesh left out); they "
                                                    "are ignored"));
}

TEST_CASE("a generated rig with two morph groups round-trips through export_gltf and import_gltf", "[gltf_import][export][morph]") {
  const Rig rig = test::make_morph_rig();
  const auto dir = test::scratch_dir("gltf_morph_roundtrip");
  const auto path = dir / "face.glb";
  REQUIRE(io::export_gltf(rig, path.string()).ok());
  auto back = io::import_gltf(path.string());
  INFO(back.error());
  REQUIRE(back.ok());
  REQUIRE(back->mesh.vertex_count() == rig.mesh.vertex_count());
  CHECK(back->mesh.indices == rig.mesh.indices);
  CHECK((back->mesh.positions - rig.mesh.positions).cwiseAbs().maxCoeff() < 1e-6f);
  REQUIRE(back->mesh.morphs.size() == rig.mesh.morphs.size());
  for (size_t g = 0; g < rig.mesh.morphs.size(); ++g) {
    const MorphGroup &a = rig.mesh.morphs[g], &b = back->mesh.morphs[g];
    INFO("group " << a.name);
    CHECK(b.name == a.name);
    CHECK(b.first_vertex == a.first_vertex);
    CHECK(b.vertex_count == a.vertex_count);
    CHECK(b.default_weights == a.default_weights);
    REQUIRE(b.targets.size() == a.targets.size());
    for (size_t k = 0; k < a.targets.size(); ++k) {
      CHECK(b.targets[k].name == a.targets[k].name);
      CHECK(b.targets[k].position_deltas == a.targets[k].position_deltas);  // the writer's float32, exactly
      REQUIRE(b.targets[k].normal_deltas.rows() == a.targets[k].normal_deltas.rows());
      // The mesh normals are unit, so the normal deltas come back as written.
      if (a.targets[k].normal_deltas.rows() > 0)
        CHECK((b.targets[k].normal_deltas - a.targets[k].normal_deltas).cwiseAbs().maxCoeff() < 1e-6f);
    }
  }
  REQUIRE(back->clips.size() == rig.clips.size());
  for (size_t c = 0; c < rig.clips.size(); ++c) {
    const Clip &a = rig.clips[c], &b = back->clips[c];
    INFO("clip " << a.name);
    CHECK(b.name == a.name);
    REQUIRE(b.weight_tracks.size() == a.weight_tracks.size());
    for (size_t t = 0; t < a.weight_tracks.size(); ++t) {
      CHECK(b.weight_tracks[t].group == a.weight_tracks[t].group);
      CHECK(b.weight_tracks[t].interpolation == a.weight_tracks[t].interpolation);
      CHECK(b.weight_tracks[t].values == a.weight_tracks[t].values);
      REQUIRE(b.weight_tracks[t].times.size() == a.weight_tracks[t].times.size());
    }
    // The clips sample to the same weights between keys (at a key, STEP would tell the float32 key time
    // written from the double one).
    for (double t = 0.0125; t <= a.duration; t += 0.025) {
      std::vector<float> wa, wb;
      sample_clip_weights(rig.mesh.morphs, a, t, wa);
      sample_clip_weights(back->mesh.morphs, b, t, wb);
      REQUIRE(wa.size() == 5);
      for (size_t m = 0; m < wa.size(); ++m) CHECK(wb[m] == Approx(wa[m]).margin(1e-6));
    }
  }
  // Sample poses: one per key time of each clip, with all five weights; "blink" moves no joint and keeps its
  // poses that differ in weights.
  for (const SamplePose& s : back->samples) CHECK(s.pose.weights.size() == 5);
  int blink = 0;
  for (const SamplePose& s : back->samples) blink += s.clip == 1;
  CHECK(blink >= 2);
}

// --- The corpus: AnimatedMorphCube (morph targets, no skin) and RobotExpressive (face targets on a rigid head).

namespace {

// The GLB's JSON and BIN chunks, read here without the importer.
struct MtGlb {
  nlohmann::json json;
  std::vector<uint8_t> bin;
};

MtGlb mt_read_glb(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  const std::vector<uint8_t> b((std::istreambuf_iterator<char>(f)), {});
  REQUIRE(b.size() > 28);
  uint32_t json_length, bin_length;
  std::memcpy(&json_length, b.data() + 12, 4);
  MtGlb out;
  out.json = nlohmann::json::parse(b.begin() + 20, b.begin() + 20 + json_length);
  std::memcpy(&bin_length, b.data() + 20 + json_length, 4);
  out.bin.assign(b.begin() + 28 + json_length, b.begin() + 28 + json_length + bin_length);
  return out;
}

// A float accessor's components (no sparse, as in these files), by its bufferView's offset and stride.
std::vector<float> mt_floats(const MtGlb& glb, int index) {
  const nlohmann::json& acc = glb.json["accessors"][index];
  REQUIRE(acc["componentType"] == 5126);
  REQUIRE_FALSE(acc.contains("sparse"));
  const nlohmann::json& view = glb.json["bufferViews"][acc["bufferView"].get<int>()];
  const std::string type = acc["type"];
  const int width = type == "SCALAR" ? 1 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 0;
  REQUIRE(width > 0);
  const size_t stride = view.value("byteStride", size_t(4 * width));
  const size_t start = view.value("byteOffset", size_t(0)) + acc.value("byteOffset", size_t(0));
  std::vector<float> out(acc["count"].get<size_t>() * width);
  for (size_t e = 0; e < acc["count"].get<size_t>(); ++e)
    std::memcpy(out.data() + e * width, glb.bin.data() + start + e * stride, 4 * width);
  return out;
}

// glTF LINEAR interpolation of a weights sampler with #T values per key, at t.
std::vector<double> mt_linear_weights(const std::vector<float>& times, const std::vector<float>& values, int n, double t) {
  std::vector<double> out(n);
  size_t i = 0;
  while (i + 1 < times.size() && times[i + 1] <= t) ++i;
  if (t <= times.front() || i + 1 >= times.size()) {
    const size_t k = t <= times.front() ? 0 : times.size() - 1;
    for (int c = 0; c < n; ++c) out[c] = values[k * n + c];
    return out;
  }
  const double u = (t - times[i]) / (double(times[i + 1]) - times[i]);
  for (int c = 0; c < n; ++c) out[c] = (1 - u) * values[i * n + c] + u * values[(i + 1) * n + c];
  return out;
}

// Every weights channel of the file against the rig's clip weights, at each key and between keys.
void mt_check_clip_weights(const MtGlb& glb, const Rig& rig) {
  int channels = 0;
  for (size_t a = 0; a < glb.json["animations"].size(); ++a) {
    const nlohmann::json& anim = glb.json["animations"][a];
    for (const nlohmann::json& ch : anim["channels"]) {
      if (ch["target"]["path"] != "weights") continue;
      ++channels;
      const nlohmann::json& sampler = anim["samplers"][ch["sampler"].get<int>()];
      REQUIRE(sampler.value("interpolation", std::string("LINEAR")) == "LINEAR");
      const std::vector<float> times = mt_floats(glb, sampler["input"]);
      const std::vector<float> values = mt_floats(glb, sampler["output"]);
      int group = -1;
      for (size_t g = 0; g < rig.mesh.morphs.size(); ++g)
        if (rig.mesh.morphs[g].gltf_node == ch["target"]["node"].get<int>()) group = static_cast<int>(g);
      REQUIRE(group >= 0);
      const int n = static_cast<int>(rig.mesh.morphs[group].targets.size());
      REQUIRE(values.size() == times.size() * n);
      const int first = first_morph_channel(rig.mesh.morphs, group);
      const Clip& clip = rig.clips[a];
      INFO("animation " << a << " (" << clip.name << ")");
      for (size_t k = 0; k < times.size(); ++k)
        for (double t : {double(times[k]), k + 1 < times.size() ? 0.3 * times[k] + 0.7 * times[k + 1] : double(times[k])}) {
          std::vector<float> w;
          sample_clip_weights(rig.mesh.morphs, clip, t, w);
          const std::vector<double> expected = mt_linear_weights(times, values, n, t);
          for (int c = 0; c < n; ++c) REQUIRE(w[first + c] == Approx(expected[c]).margin(1e-6));
        }
    }
  }
  CHECK(channels > 0);
}

}  // namespace

TEST_CASE("import_gltf: the corpus AnimatedMorphCube (no skin) opens in morph mode with its weights clip",
          "[corpus][gltf_import][morph]") {
  TANGIBLE_REQUIRE_CORPUS();
  const auto path = test::corpus_dir() / "bad-inputs/AnimatedMorphCube_noskin/AnimatedMorphCube.glb";
  auto rig = io::import_gltf(path.string());
  INFO(rig.error());
  REQUIRE(rig.ok());
  CHECK(rig->report.morph_only);
  CHECK(rig->skeleton.joint_count() == 1);
  REQUIRE(rig->mesh.morphs.size() == 1);
  const MorphGroup& group = rig->mesh.morphs[0];
  CHECK(group.name == "AnimatedMorphCube");
  CHECK(group.vertex_count == rig->mesh.vertex_count());
  REQUIRE(group.targets.size() == 2);
  CHECK(group.targets[0].name == "AnimatedMorphCube 0");  // the file has no targetNames
  CHECK(group.targets[0].normal_deltas.rows() == group.vertex_count);
  CHECK(group.default_weights == std::vector<float>{0, 0});
  REQUIRE(rig->clips.size() == 1);
  CHECK(rig->clips[0].name == "Square");
  REQUIRE(rig->clips[0].weight_tracks.size() == 1);
  CHECK(rig->clips[0].key_times.size() == 127);
  const MtGlb glb = mt_read_glb(path);
  mt_check_clip_weights(glb, *rig);
  // The deltas: the file's POSITION deltas by the node's linear part (rotation, scale 100).
  const nlohmann::json& prim = glb.json["meshes"][0]["primitives"][0];
  const nlohmann::json& node = glb.json["nodes"][0];
  const Eigen::Quaterniond q(node["rotation"][3], node["rotation"][0], node["rotation"][1], node["rotation"][2]);
  const Eigen::Matrix3d linear = q.normalized().toRotationMatrix() * 100.0;
  for (int k = 0; k < 2; ++k) {
    const std::vector<float> d = mt_floats(glb, prim["targets"][k]["POSITION"]);
    REQUIRE(d.size() == size_t(3 * group.vertex_count));
    double worst = 0;
    for (int v = 0; v < group.vertex_count; ++v) {
      const Eigen::Vector3d expected = linear * Eigen::Vector3d(d[3 * v], d[3 * v + 1], d[3 * v + 2]);
      worst = std::max(worst, (group.targets[k].position_deltas.row(v).transpose().cast<double>() - expected).norm());
    }
    CHECK(worst < 1e-4);
  }
  // Its sample poses differ only in weights (the cube never moves): none of them is dropped for that.
  CHECK(rig->samples.size() + rig->report.dropped_duplicate_poses == 127);
  CHECK(rig->samples.size() > 2);
  for (const SamplePose& s : rig->samples) CHECK(s.pose.weights.size() == 2);
}

TEST_CASE("import_gltf: the corpus RobotExpressive's face targets, names, counts and clip weights", "[corpus][gltf_import][morph]") {
  TANGIBLE_REQUIRE_CORPUS();
  const auto path = test::corpus_dir() / "RobotExpressive/RobotExpressive.glb";
  auto rig = io::import_gltf(path.string());
  INFO(rig.error());
  REQUIRE(rig.ok());
  CHECK_FALSE(rig->report.morph_only);
  const MtGlb glb = mt_read_glb(path);
  REQUIRE(rig->mesh.morphs.size() == 1);
  const MorphGroup& head = rig->mesh.morphs[0];
  CHECK(head.name == "Head");
  CHECK(head.gltf_node == 13);
  std::vector<std::string> names;
  for (const MorphTarget& t : head.targets) names.push_back(t.name);
  CHECK(names == std::vector<std::string>{"Angry", "Surprised", "Sad"});
  CHECK(head.default_weights == std::vector<float>{0, 0, 0});
  // The head's vertices: its mesh's three primitives, one after the other.
  int vertices = 0;
  for (const nlohmann::json& p : glb.json["meshes"][2]["primitives"])
    vertices += glb.json["accessors"][p["attributes"]["POSITION"].get<int>()]["count"].get<int>();
  CHECK(head.vertex_count == vertices);
  for (const MorphTarget& t : head.targets) {
    CHECK(t.position_deltas.rows() == vertices);
    CHECK(t.normal_deltas.rows() == 0);  // the file has POSITION deltas only
    CHECK(t.position_deltas.cwiseAbs().maxCoeff() > 0);
  }
  CHECK_THAT(mt_joined(rig->report.notes), Contains("3 blend shapes on mesh Head"));
  REQUIRE(rig->clips.size() == 14);
  for (const Clip& c : rig->clips) CHECK(c.weight_tracks.size() == 1);
  mt_check_clip_weights(glb, *rig);
  for (const SamplePose& s : rig->samples) CHECK(s.pose.weights.size() == 3);
}

namespace {

// What the importer promises about blend shapes, for any file it accepts.
void mt_check_morph_invariants(const Rig& rig) {
  const SkinnedMesh& m = rig.mesh;
  int end = 0;
  for (const MorphGroup& g : m.morphs) {
    REQUIRE(g.first_vertex >= end);
    REQUIRE(g.vertex_count >= 0);
    REQUIRE(g.first_vertex + g.vertex_count <= m.vertex_count());
    end = g.first_vertex + g.vertex_count;
    REQUIRE_FALSE(g.targets.empty());
    REQUIRE(g.default_weights.size() == g.targets.size());
    for (const MorphTarget& t : g.targets) {
      REQUIRE(t.position_deltas.rows() == g.vertex_count);
      REQUIRE((t.normal_deltas.rows() == 0 || t.normal_deltas.rows() == g.vertex_count));
      REQUIRE(t.position_deltas.allFinite());
    }
  }
  for (const Clip& c : rig.clips)
    for (const WeightTrack& t : c.weight_tracks) {
      REQUIRE(t.group >= 0);
      REQUIRE(t.group < static_cast<int>(m.morphs.size()));
      const size_t per_key = (t.interpolation == Interpolation::kCubicSpline ? 3 : 1) * m.morphs[t.group].targets.size();
      REQUIRE_FALSE(t.times.empty());
      REQUIRE(t.values.size() == per_key * t.times.size());
    }
  for (const SamplePose& s : rig.samples)
    REQUIRE(static_cast<int>(s.pose.weights.size()) == (m.morphs.empty() ? 0 : m.morph_channel_count()));
}

// Every number of the JSON, by its JSON pointer.
void mt_number_pointers(const nlohmann::json& j, const nlohmann::json::json_pointer& at,
                        std::vector<nlohmann::json::json_pointer>& out) {
  if (j.is_number()) out.push_back(at);
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) mt_number_pointers(it.value(), at / it.key(), out);
  if (j.is_array())
    for (size_t i = 0; i < j.size(); ++i) mt_number_pointers(j[i], at / std::to_string(i), out);
}

}  // namespace

TEST_CASE("import_gltf: morph files with any number changed load with their invariants or fail with a message",
          "[gltf_import][morph]") {
  // A structured mutation pass in the ordinary build (the libFuzzer harness, tests/fuzz, goes further).
  TestGltf skinned = test::make_test_gltf();
  skinned.doc["meshes"][0]["primitives"][0]["targets"] = {
      {{"POSITION", skinned.add_accessor(std::vector<float>(12, 0.1f), 5126, "VEC3", 4)}}};
  const int out = skinned.add_accessor(std::vector<float>{0, 1}, 5126, "SCALAR", 2);
  skinned.doc["animations"][0]["samplers"].push_back({{"input", 5}, {"output", out}});
  skinned.doc["animations"][0]["channels"].push_back({{"sampler", 2}, {"target", {{"node", 0}, {"path", "weights"}}}});
  int loaded = 0, refused = 0;
  for (const TestGltf& base : {mt_morph_only_gltf(), skinned}) {
    std::vector<nlohmann::json::json_pointer> numbers;
    mt_number_pointers(base.doc, nlohmann::json::json_pointer(), numbers);
    for (const auto& at : numbers)
      for (double value : {-1.0, 0.0, 1.0, 2.0, 5.0, 1e9, 0.5}) {
        TestGltf g = base;
        g.doc[at] = value;
        auto rig = mt_load(g);
        INFO(at.to_string() << " = " << value);
        if (rig.ok()) {
          ++loaded;
          mt_check_morph_invariants(*rig);
        } else {
          ++refused;
          REQUIRE_FALSE(rig.error().empty());
        }
      }
  }
  CHECK(loaded > 0);
  CHECK(refused > 0);
}

TEST_CASE("a part that reaches outside its morph group is written with zero deltas there and morphs the same",
          "[gltf_import][export][morph]") {
  Rig rig = test::make_morph_rig();
  rig.mesh.indices[rig.mesh.parts[1].first_index] = 0;  // a head triangle uses body vertex 0
  auto bytes = io::export_glb_bytes(rig, "reach.glb");
  INFO(bytes.error());
  REQUIRE(bytes.ok());
  auto back = io::import_gltf_from_memory(std::vector<unsigned char>(bytes->begin(), bytes->end()), "reach.glb");
  INFO(back.error());
  REQUIRE(back.ok());
  REQUIRE(back->mesh.indices.size() == rig.mesh.indices.size());
  CHECK(back->mesh.vertex_count() == rig.mesh.vertex_count() + 1);  // vertex 0 also in the head's primitive
  CHECK(back->mesh.morphs[0].vertex_count == 9);
  // Every triangle corner morphs to the same place, at any weights.
  for (const std::vector<float>& w : {std::vector<float>{1, 0, 0, 0, 0}, std::vector<float>{0.2f, 0.7f, 1, 0.5f, 1}}) {
    VertexRows3f a, b;
    morph_bind_vertices(rig.mesh, w, a, nullptr);
    morph_bind_vertices(back->mesh, w, b, nullptr);
    for (size_t i = 0; i < rig.mesh.indices.size(); ++i)
      REQUIRE((a.row(rig.mesh.indices[i]) - b.row(back->mesh.indices[i])).norm() < 1e-6f);
  }
}

TEST_CASE("import_gltf: morphed normals under a non-uniform node scale are the placed file normals", "[gltf_import][morph]") {
  TestGltf g = mt_morph_only_gltf();
  g.doc["nodes"][0]["scale"] = {1.0, 3.0, 0.5};
  g.doc["nodes"][0]["rotation"] = {0.2, 0.3, 0.1, 0.927362};  // not unit: the importer normalises it
  // Tilted file normals, so that the scale stretches them unequally.
  const float nx = 0.6f, nz = 0.8f;
  const size_t offset = g.doc["bufferViews"][g.doc["accessors"][1]["bufferView"].get<int>()]["byteOffset"].get<size_t>();
  for (int v = 0; v < 4; ++v) {
    const float n[3] = {v % 2 ? nx : 0.0f, 0.0f, v % 2 ? nz : 1.0f};
    std::memcpy(g.bin.data() + offset + 12 * v, n, 12);
  }
  auto rig = mt_load(g);
  INFO(rig.error());
  REQUIRE(rig.ok());
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.927362, 0.2, 0.3, 0.1).normalized();
  const Eigen::Matrix3d linear = q.toRotationMatrix() * Eigen::Vector3d(1, 3, 0.5).asDiagonal();
  const Eigen::Matrix3d normal_matrix = linear.inverse().transpose();
  for (float w1 : {0.0f, 0.4f, 1.0f}) {
    VertexRows3f positions, normals;
    morph_bind_vertices(rig->mesh, {0.0f, w1}, positions, &normals);
    for (int v = 0; v < 4; ++v) {
      const Eigen::Vector3d file_normal(v % 2 ? nx : 0.0, 0.0, v % 2 ? nz : 1.0);
      const Eigen::Vector3d expected = (normal_matrix * (file_normal + w1 * Eigen::Vector3d(0.5, 0, 0))).normalized();
      INFO("vertex " << v << " weight " << w1);
      CHECK((normals.row(v).transpose().cast<double>() - expected).norm() < 1e-5);
    }
  }
}
