// The importer on every corpus model: counts against the corpus README table, and the skeleton, bind pose
// and clip poses against the independent reference reader gltfref.py.
#include <cmath>
#include <map>
#include <set>

#include "core/rig/clip_sampling.h"
#include "core/rig/forward_kinematics.h"
#include "core/rig/skinning.h"
#include "gltf_reference.h"
#include "io/gltf_import.h"
#include "test_support.h"

using namespace tangible;

namespace {

struct CorpusModel {
  const char* path;  // under the corpus folder
  int joints, deforming, clips, triangles;  // the README table
};

// ../shared/corpus/README.md, "skin joints (deforming)", "clips", "triangles" (RobotExpressive: 36 deforming
// counting rigid meshes on joints).
const CorpusModel kModels[] = {
    {"KhronosFox/Fox.glb", 24, 22, 3, 576},
    {"QuaterniusHorse/Horse.glb", 50, 45, 13, 2182},
    {"QuaterniusWolf/Wolf.glb", 51, 46, 12, 1962},
    {"QuaterniusDragon/Dragon.glb", 27, 26, 5, 1344},
    {"QuaterniusSnake/Snake.glb", 15, 12, 4, 1618},
    {"QuaterniusApatosaurus/Apatosaurus.glb", 29, 27, 6, 1438},
    {"RobotExpressive/RobotExpressive.glb", 43, 36, 14, 3237},
    {"RiggedFigure/RiggedFigure.glb", 19, 19, 1, 256},
    {"RiggedSimple/RiggedSimple.glb", 2, 2, 1, 188},
};

int deforming_count(const Skeleton& s) {
  int n = 0;
  for (uint8_t d : s.deforming) n += d;
  return n;
}


}  // namespace

TEST_CASE("import_gltf: every corpus model has the README's counts", "[corpus][gltf_import]") {
  TANGIBLE_REQUIRE_CORPUS();
  for (const CorpusModel& model : kModels) {
    const std::string path = (test::corpus_dir() / model.path).string();
    INFO(path);
    auto rig = io::import_gltf(path);
    REQUIRE(rig.ok());
    CHECK(rig->skeleton.joint_count() == model.joints);
    CHECK(deforming_count(rig->skeleton) == model.deforming);
    CHECK(static_cast<int>(rig->clips.size()) == model.clips);
    CHECK(rig->mesh.triangle_count() == model.triangles);
    // Structural invariants every later stage relies on.
    for (int j = 0; j < rig->skeleton.joint_count(); ++j) CHECK(rig->skeleton.parents[j] < j);
    for (uint32_t i : rig->mesh.indices) REQUIRE(i < static_cast<uint32_t>(rig->mesh.vertex_count()));
    for (int v = 0; v < rig->mesh.vertex_count(); ++v) {
      REQUIRE(std::abs(rig->mesh.weights.row(v).sum() - 1.0f) < 1e-5f);
      for (int k = 0; k < kMaxInfluences; ++k) REQUIRE(rig->mesh.joints(v, k) < rig->skeleton.joint_count());
      REQUIRE(std::abs(rig->mesh.normals.row(v).norm() - 1.0f) < 1e-4f);
    }
    std::set<std::string> names;
    for (const Clip& c : rig->clips) CHECK(names.insert(c.name).second);
    CHECK(!rig->samples.empty());
    // Without the mesh: the same skeleton, deforming flags and clips.
    io::ImportOptions no_mesh;
    no_mesh.load_mesh = false;
    auto light = io::import_gltf(path, no_mesh);
    REQUIRE(light.ok());
    CHECK(light->mesh.vertex_count() == 0);
    CHECK(light->skeleton.deforming == rig->skeleton.deforming);
    CHECK(light->clips.size() == rig->clips.size());
    CHECK(light->samples.size() == rig->samples.size());
  }
}

TEST_CASE("import_gltf: corpus skeletons, bind poses and clip poses match gltfref", "[corpus][gltf_import]") {
  TANGIBLE_REQUIRE_CORPUS();
  for (const CorpusModel& model : kModels) {
    const std::string path = (test::corpus_dir() / model.path).string();
    INFO(path);
    auto rig = io::import_gltf(path);
    REQUIRE(rig.ok());
    const Skeleton& sk = rig->skeleton;

    const nlohmann::json info = test::run_gltfref({"info", path});
    CHECK(info["joints"].get<int>() == sk.joint_count());
    CHECK(info["vertices"].get<int>() == rig->mesh.vertex_count());
    CHECK(info["triangles_meshes"].get<int>() == rig->mesh.triangle_count());
    std::set<int> ref_deforming = info["deforming_nodes"].get<std::set<int>>(), ours;
    for (int j = 0; j < sk.joint_count(); ++j)
      if (sk.deforming[j]) ours.insert(sk.gltf_nodes[j]);
    CHECK(ours == ref_deforming);
    std::set<int> ref_roots = info["roots"].get<std::set<int>>(), our_roots;
    for (int r : sk.roots()) our_roots.insert(sk.gltf_nodes[r]);
    CHECK(our_roots == ref_roots);
    REQUIRE(info["clips"].size() == rig->clips.size());
    for (size_t c = 0; c < rig->clips.size(); ++c) {
      const nlohmann::json& rc = info["clips"][c];
      CHECK(rc["keyframes"].get<size_t>() == rig->clips[c].key_times.size());
      CHECK(std::abs(rc["duration"].get<double>() - rig->clips[c].duration) < 1e-6);
      if (rc["name"].is_string()) CHECK(rc["name"].get<std::string>() == rig->clips[c].name);
      else CHECK(rig->clips[c].name == "clip" + std::to_string(c));
    }

    // Bind pose (from the IBMs) and default pose (node TRS), world joint positions.
    const nlohmann::json bind = test::run_gltfref({"bindpose", path});
    const double diag = bind["summary"]["bind_bbox_diagonal"].get<double>();
    CHECK(std::abs(bind_diagonal(sk) - diag) < 1e-6 * std::max(1.0, diag));
    const double tol = 1e-5 * diag;
    Matrix4dVector bind_world, default_world;
    forward_kinematics(sk, bind_pose(sk), bind_world);
    forward_kinematics(sk, default_pose(sk), default_world);
    for (int j = 0; j < sk.joint_count(); ++j) {
      const nlohmann::json& rj = bind["joints"][std::to_string(sk.gltf_nodes[j])];
      INFO("joint " << sk.names[j]);
      CHECK((bind_world[j].block<3, 1>(0, 3) - test::json_vec3(rj["world_position"])).norm() < tol);
      CHECK((default_world[j].block<3, 1>(0, 3) - test::json_vec3(rj["fk_world_position"])).norm() < tol);
    }

    // The skinned mesh surrounds its skeleton: its vertices are in world bind space, not 100x off.
    const Eigen::Vector3f lo = rig->mesh.positions.colwise().minCoeff(), hi = rig->mesh.positions.colwise().maxCoeff();
    int inside = 0;
    for (int j = 0; j < sk.joint_count(); ++j) {
      const Eigen::Vector3f p = bind_world[j].block<3, 1>(0, 3).cast<float>();
      const float slack = 0.1f * static_cast<float>(diag);
      inside += (p.array() >= lo.array() - slack).all() && (p.array() <= hi.array() + slack).all();
    }
    CHECK(inside >= sk.joint_count() * 3 / 4);

    // Clip poses: the first two clips at a time between keys and past the end (clamped).
    for (size_t c = 0; c < std::min<size_t>(2, rig->clips.size()); ++c) {
      const Clip& clip = rig->clips[c];
      const double t_mid = clip.key_times.size() > 1
                               ? 0.5 * (clip.key_times[clip.key_times.size() / 2 - 1] + clip.key_times[clip.key_times.size() / 2]) + 1e-3
                               : clip.duration;
      for (double t : {t_mid, clip.duration + 1.0}) {
        INFO("clip " << clip.name << " t " << t);
        const nlohmann::json pose = test::run_gltfref({"pose", path, std::to_string(c), std::to_string(t)});
        const double ts = std::stod(std::to_string(t));  // the time exactly as passed to the reference
        Matrix4dVector world;
        forward_kinematics(sk, sample_clip(sk, clip, ts), world);
        double worst = 0.0;
        for (int j = 0; j < sk.joint_count(); ++j)
          worst = std::max(worst, (world[j].block<3, 1>(0, 3) - test::json_vec3(pose[std::to_string(sk.gltf_nodes[j])]["world_position"])).norm());
        CHECK(worst < tol);
      }
    }
  }
}

TEST_CASE("import_gltf: skinning the bind pose leaves corpus meshes in place", "[corpus][gltf_import]") {
  TANGIBLE_REQUIRE_CORPUS();
  for (const CorpusModel& model : kModels) {
    const std::string path = (test::corpus_dir() / model.path).string();
    INFO(path);
    auto rig = io::import_gltf(path);
    REQUIRE(rig.ok());
    Matrix4dVector bind_world, skin;
    forward_kinematics(rig->skeleton, bind_pose(rig->skeleton), bind_world);
    skinning_matrices(bind_world, bind_world, skin);
    Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> p;
    linear_blend_skinning(rig->mesh, skin, p, nullptr);
    const double diag = bind_diagonal(rig->skeleton);
    CHECK((p - rig->mesh.positions).cwiseAbs().maxCoeff() < 1e-5 * diag);
  }
}
