// GPU morph targets (SkinnedMeshRenderer: deltas from buffer textures, added before skinning) against the CPU
// reference core::morph_bind_vertices then core::linear_blend_skinning, read back through transform
// feedback: the GPU layout first (render/morph_texels.h, no GL), then a generated mesh of many targets, the
// demo face and (tagged [corpus]) every corpus model with morph targets; and pictures at two weight settings.
#include <bit>
#include <filesystem>
#include <memory>
#include <random>

#include "core/rig/clip_sampling.h"
#include "core/rig/morphing.h"
#include "core/rig/skinning.h"
#include "gl_context.h"
#include "io/gltf_import.h"
#include "render/character_scene.h"
#include "render/image_io.h"
#include "render/morph_texels.h"
#include "render/render_target.h"
#include "render/scene_renderer.h"
#include "render/skinned_mesh_renderer.h"
#include "synthetic_rig.h"
#include "test_support.h"

using namespace tangible;
using namespace tangible::render;

namespace {

using MorphRows = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;

// Adds `targets` random targets over vertices [first, first + count) of the mesh: position deltas up to
// `size` metres per axis, normal deltas (up to 0.5) on two targets of three.
void add_random_morph_group(SkinnedMesh& mesh, int first, int count, int targets, float size, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  MorphGroup g;
  g.name = "group" + std::to_string(mesh.morphs.size());
  g.first_vertex = first;
  g.vertex_count = count;
  for (int k = 0; k < targets; ++k) {
    MorphTarget t;
    t.name = g.name + " " + std::to_string(k);
    t.position_deltas.resize(count, 3);
    t.normal_deltas.resize(k % 3 == 2 ? 0 : count, 3);
    for (int i = 0; i < count; ++i) {
      // Smooth over the range (like a real expression) plus noise, so neighbouring vertices differ.
      const float s = std::sin(3.0f * i / count + k);
      t.position_deltas.row(i) << size * (s + 0.3f * u(rng)), size * 0.5f * u(rng), size * (0.5f * s + 0.3f * u(rng));
      if (t.normal_deltas.rows()) t.normal_deltas.row(i) << 0.5f * u(rng), 0.5f * u(rng), 0.5f * u(rng);
    }
    g.targets.push_back(std::move(t));
    g.default_weights.push_back(k % 4 == 0 ? 0.5f : 0.0f);
  }
  mesh.morphs.push_back(std::move(g));
}

// The synthetic tube (640 vertices, 10 joints, up to 8 influences) with 236 targets in 3 groups: 20 over
// vertices 64..319, 16 over 400..599, 200 over 608..639; vertices 0..63, 320..399 and 600..607 in none.
Rig make_morph_tube_rig() {
  Rig rig = test::make_tube_rig();
  rig.source_path = "synthetic-morph-tube";
  std::mt19937 rng(18);
  add_random_morph_group(rig.mesh, 64, 256, 20, 0.01f, rng);
  add_random_morph_group(rig.mesh, 400, 200, 16, 0.02f, rng);
  add_random_morph_group(rig.mesh, 608, 32, 200, 0.002f, rng);
  return rig;
}

// Weights in [-0.5, 1.5] (glTF allows any), a quarter of them 0.
std::vector<float> random_morph_weights(int channels, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.5f, 1.5f);
  std::vector<float> w(channels);
  for (float& x : w) x = u(rng);
  for (int m = 0; m < channels; m += 4) w[m] = 0.0f;
  return w;
}

double bind_diagonal(const SkinnedMesh& mesh) {
  return (mesh.positions.colwise().maxCoeff() - mesh.positions.colwise().minCoeff()).cast<double>().norm();
}

// CPU reference of a pose (its weights included): morph, then skin.
void cpu_morph_and_skin(const Rig& rig, const Pose& pose, MorphRows& positions, MorphRows& normals) {
  Matrix4dVector bind_world, world, skin;
  forward_kinematics(rig.skeleton, bind_pose(rig.skeleton), bind_world);
  forward_kinematics(rig.skeleton, pose, world);
  skinning_matrices(world, bind_world, skin);
  MorphRows bind_p, bind_n;
  morph_bind_vertices(rig.mesh, pose.weights, bind_p, &bind_n);
  linear_blend_skinning(rig.mesh, skin, bind_p, &bind_n, positions, &normals);
}

struct MorphDiff {
  double position = 0, normal = 0;  // max vertex distance (metres), max normal chord
  double moved = 0;                 // max distance the morph moved a skinned vertex (to show it did)
};

// Poses a CharacterScene as the window does (set_pose, weights with it), reads its mesh back from the GPU
// and compares with the CPU reference.
MorphDiff compare_morph_gpu_cpu(const Rig& rig, const Pose& pose) {
  auto scene = CharacterScene::create(rig);
  INFO(scene.error());
  REQUIRE(scene.ok());
  const Status posed = (*scene)->set_pose(pose);
  INFO(posed.error());
  REQUIRE(posed.ok());
  MorphRows gpu_p, gpu_n, cpu_p, cpu_n;
  const Status gpu = (*scene)->mesh_pass().mesh.skin_on_gpu(gpu_p, gpu_n);
  INFO(gpu.error());
  REQUIRE(gpu.ok());
  cpu_morph_and_skin(rig, pose, cpu_p, cpu_n);
  REQUIRE(gpu_p.rows() == cpu_p.rows());
  MorphDiff d;
  d.position = (gpu_p - cpu_p).rowwise().norm().maxCoeff();
  d.normal = (gpu_n - cpu_n).rowwise().norm().maxCoeff();
  Pose unmorphed = pose;
  unmorphed.weights.assign(rig.mesh.morph_channel_count(), 0.0f);
  MorphRows plain_p, plain_n;
  cpu_morph_and_skin(rig, unmorphed, plain_p, plain_n);
  d.moved = (cpu_p - plain_p).rowwise().norm().maxCoeff();
  return d;
}

}  // namespace

// ---- The layout (no GL) ----------------------------------------------------------------------------------

TEST_CASE("morph texels: invalid groups are errors naming the group", "[render][morph]") {
  Rig rig = make_morph_tube_rig();
  SkinnedMesh& m = rig.mesh;
  SECTION("a group past the mesh") {
    m.morphs[2].vertex_count = 40;
    auto r = pack_morph_texels(m, 1 << 24);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error(), Catch::Contains("morph group 2") && Catch::Contains("reach past"));
  }
  SECTION("a negative first vertex") {
    m.morphs[0].first_vertex = -1;
    CHECK_FALSE(pack_morph_texels(m, 1 << 24).ok());
  }
  SECTION("overlapping groups") {
    m.morphs[1].first_vertex = 300;
    auto r = pack_morph_texels(m, 1 << 24);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error(), Catch::Contains("overlaps group 0 at vertex 300"));
  }
  SECTION("a target with too few deltas") {
    m.morphs[1].targets[3].position_deltas.resize(10, 3);
    auto r = pack_morph_texels(m, 1 << 24);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error(), Catch::Contains("target 3 has 10 position"));
  }
  SECTION("normal deltas neither none nor one per vertex") {
    m.morphs[0].targets[0].normal_deltas.resize(5, 3);
    CHECK_FALSE(pack_morph_texels(m, 1 << 24).ok());
  }
  SECTION("more texels than the GL's buffer textures hold") {
    auto r = pack_morph_texels(m, 1000);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error(), Catch::Contains("more than this GL's"));
  }
  SECTION("and the renderer passes the error on") {
    test::gl_context();
    m.morphs[1].first_vertex = 300;
    auto r = SkinnedMeshRenderer::create(m, rig.skeleton.joint_count());
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error(), Catch::Contains("overlaps"));
  }
}

TEST_CASE("morph texels: stored per group, targets contiguous, normals only where a target has them",
          "[render][morph]") {
  const Rig rig = make_morph_tube_rig();
  const SkinnedMesh& m = rig.mesh;
  SECTION("a mesh without groups packs to nothing") {
    SkinnedMesh plain = m;
    plain.morphs.clear();
    auto r = pack_morph_texels(plain, 1 << 24);
    REQUIRE(r.ok());
    CHECK(r->channel_count() == 0);
    CHECK(r->texel_count() == 0);
    CHECK(r->vertex_refs.empty());
  }
  auto r = pack_morph_texels(m, 1 << 24);
  INFO(r.error());
  REQUIRE(r.ok());
  REQUIRE(r->channel_count() == 236);
  REQUIRE(r->group_count() == 3);
  CHECK(r->group_first_channel == std::vector<int>{0, 20, 36});
  // Texels: per target its group's vertices only, once for positions and once more where it has normals.
  int64_t expected = 0;
  for (const MorphGroup& g : m.morphs)
    for (const MorphTarget& t : g.targets) expected += g.vertex_count * (t.normal_deltas.rows() ? 2 : 1);
  CHECK(r->texel_count() == expected);
  CHECK(expected < 236LL * m.vertex_count() / 4);  // far below a #M x #V block
  CHECK(r->default_weights == default_morph_weights(m.morphs));
  // Every (vertex, target) delta is where the reference says, and vertices outside groups refer to none.
  int checked = 0;
  for (int v = 0; v < m.vertex_count(); ++v) {
    const int g = r->vertex_refs[2 * v], i = r->vertex_refs[2 * v + 1];
    int want_group = -1;
    for (size_t k = 0; k < m.morphs.size(); ++k)
      if (v >= m.morphs[k].first_vertex && v < m.morphs[k].first_vertex + m.morphs[k].vertex_count)
        want_group = static_cast<int>(k);
    REQUIRE(g == want_group);
    if (g < 0) continue;
    REQUIRE(i == v - m.morphs[g].first_vertex);
    for (size_t k = 0; k < m.morphs[g].targets.size(); ++k) {
      const MorphTarget& t = m.morphs[g].targets[k];
      const MorphTexels::Target& packed = r->targets[r->group_first_channel[g] + k];
      for (int c = 0; c < 3; ++c) REQUIRE(r->deltas[4 * (packed.position_texel + i) + c] == t.position_deltas(i, c));
      REQUIRE((packed.normal_texel < 0) == (t.normal_deltas.rows() == 0));
      if (packed.normal_texel >= 0)
        for (int c = 0; c < 3; ++c) REQUIRE(r->deltas[4 * (packed.normal_texel + i) + c] == t.normal_deltas(i, c));
      ++checked;
    }
  }
  CHECK(checked == 256 * 20 + 200 * 16 + 32 * 200);
}

TEST_CASE("morph texels: the active list holds the non-zero weights of each group in channel order",
          "[render][morph]") {
  SkinnedMesh m = make_morph_tube_rig().mesh;
  m.morphs.resize(2);  // 20 + 16 channels
  auto r = pack_morph_texels(m, 1 << 24);
  REQUIRE(r.ok());
  std::vector<int32_t> list;
  SECTION("weights of another count are an error") {
    const Status s = active_morph_texels(*r, std::vector<float>(35, 1.0f), list);
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.error(), Catch::Contains("35 morph weights for 36"));
  }
  SECTION("all zero: empty ranges only") {
    REQUIRE(active_morph_texels(*r, std::vector<float>(36, 0.0f), list).ok());
    CHECK(list == std::vector<int32_t>{2, 2, 0, 0, 2, 2, 0, 0});
  }
  SECTION("some weights") {
    std::vector<float> w(36, 0.0f);
    w[3] = 0.25f;
    w[2] = -2.0f;  // any real
    w[25] = 1.0f;
    REQUIRE(active_morph_texels(*r, w, list).ok());
    REQUIRE(list.size() == 4u * (2 + 3));
    CHECK(list[0] == 2);  // group 0: entries [2, 4)
    CHECK(list[1] == 4);
    CHECK(list[4] == 4);  // group 1: entries [4, 5)
    CHECK(list[5] == 5);
    const auto entry = [&](int e, int channel, float weight) {
      INFO("entry " << e);
      CHECK(list[4 * e] == r->targets[channel].position_texel);
      CHECK(list[4 * e + 1] == r->targets[channel].normal_texel);
      CHECK(std::bit_cast<float>(list[4 * e + 2]) == weight);
    };
    entry(2, 2, -2.0f);
    entry(3, 3, 0.25f);
    entry(4, 25, 1.0f);
    CHECK(r->targets[2].normal_texel == -1);  // every third target has no normal deltas
  }
  SECTION("empty weights are the defaults") {
    std::vector<int32_t> from_defaults;
    REQUIRE(active_morph_texels(*r, {}, list).ok());
    REQUIRE(active_morph_texels(*r, default_morph_weights(m.morphs), from_defaults).ok());
    CHECK(list == from_defaults);
    CHECK(list.size() == 4u * (2 + 5 + 4));  // defaults 0.5 on every fourth target
  }
}

// ---- GPU against the CPU reference -----------------------------------------------------------------------

TEST_CASE("skinned mesh renderer: morph weights of the wrong count are errors", "[render][morph]") {
  test::gl_context();
  const Rig rig = make_morph_tube_rig();
  auto r = SkinnedMeshRenderer::create(rig.mesh, rig.skeleton.joint_count());
  INFO(r.error());
  REQUIRE(r.ok());
  CHECK(r->morph_channel_count() == 236);
  CHECK(r->active_morph_count() == 5 + 4 + 50);  // the defaults
  CHECK_FALSE(r->set_weights(std::vector<float>(235, 0.0f)).ok());
  CHECK(r->active_morph_count() == 59);  // unchanged
  CHECK(r->set_weights(std::vector<float>(236, 0.0f)).ok());
  CHECK(r->active_morph_count() == 0);
  SECTION("a mesh without morphs takes no weights but empty ones") {
    const Rig plain = test::make_tube_rig();
    auto p = SkinnedMeshRenderer::create(plain.mesh, plain.skeleton.joint_count());
    REQUIRE(p.ok());
    CHECK(p->set_weights({}).ok());
    CHECK_FALSE(p->set_weights({0.5f}).ok());
  }
  SECTION("and the scene says so for a pose") {
    auto scene = CharacterScene::create(rig);
    REQUIRE(scene.ok());
    Pose pose = bind_pose(rig.skeleton);
    pose.weights = {1.0f, 2.0f};
    CHECK_FALSE((*scene)->set_pose(pose).ok());
  }
}

TEST_CASE("GPU morph + skin matches the CPU reference on a generated mesh of 236 targets in 3 groups",
          "[render][morph]") {
  test::gl_context();
  const Rig rig = make_morph_tube_rig();
  const double diagonal = bind_diagonal(rig.mesh);
  double worst = 0, worst_normal = 0, moved = 0;
  for (unsigned seed : {1u, 2u, 3u}) {
    Pose pose = test::bent_pose(rig.skeleton, 0.1 * seed, 0.2);
    pose.weights = random_morph_weights(rig.mesh.morph_channel_count(), seed);
    const MorphDiff d = compare_morph_gpu_cpu(rig, pose);
    worst = std::max(worst, d.position);
    worst_normal = std::max(worst_normal, d.normal);
    moved = std::max(moved, d.moved);
  }
  // Empty weights: the defaults, on the bind pose.
  Pose defaults = bind_pose(rig.skeleton);
  const MorphDiff d = compare_morph_gpu_cpu(rig, defaults);
  worst = std::max(worst, d.position);
  worst_normal = std::max(worst_normal, d.normal);
  WARN("generated tube, 236 targets: max GPU-CPU vertex distance " << worst << " (" << worst / diagonal
                                                                   << " of the bind diagonal " << diagonal
                                                                   << "), max normal difference " << worst_normal
                                                                   << ", morphs moved vertices up to " << moved);
  CHECK(moved > 0.02);  // the morphs did something the comparison could miss
  CHECK(d.moved > 0.001);
  CHECK(worst <= 1e-5 * diagonal);
  CHECK(worst_normal < 1e-4);
}

TEST_CASE("GPU morphing skips zero weights and vertices outside groups exactly", "[render][morph]") {
  test::gl_context();
  const Rig rig = make_morph_tube_rig();
  Rig plain = rig;
  plain.mesh.morphs.clear();
  const Pose pose = test::bent_pose(rig.skeleton, 0.3, 0.1);
  const auto gpu = [&](const Rig& r, const std::vector<float>& weights, MorphRows& p, MorphRows& n) {
    auto renderer = SkinnedMeshRenderer::create(r.mesh, r.skeleton.joint_count());
    REQUIRE(renderer.ok());
    Matrix4dVector bw, w, skin;
    forward_kinematics(r.skeleton, bind_pose(r.skeleton), bw);
    forward_kinematics(r.skeleton, pose, w);
    skinning_matrices(w, bw, skin);
    REQUIRE(renderer->set_skin(skin).ok());
    REQUIRE(renderer->set_weights(weights).ok());
    REQUIRE(renderer->skin_on_gpu(p, n).ok());
  };
  MorphRows plain_p, plain_n, zero_p, zero_n, some_p, some_n;
  gpu(plain, {}, plain_p, plain_n);
  gpu(rig, std::vector<float>(236, 0.0f), zero_p, zero_n);
  CHECK(zero_p == plain_p);  // bit for bit: the same shader path as a mesh without morphs
  CHECK(zero_n == plain_n);
  std::vector<float> w(236, 0.0f);
  w[20] = 1.0f;  // group 1 only (vertices 400..599)
  gpu(rig, w, some_p, some_n);
  int moved_outside = 0, moved_inside = 0;
  for (int v = 0; v < rig.mesh.vertex_count(); ++v) {
    const bool inside = v >= 400 && v < 600;
    const bool moved = some_p.row(v) != plain_p.row(v);
    (inside ? moved_inside : moved_outside) += moved;
  }
  CHECK(moved_outside == 0);
  CHECK(moved_inside == 200);
}

TEST_CASE("the mesh pass draws the morphed mesh", "[render][morph]") {
  test::gl_context();
  const Rig rig = make_morph_tube_rig();
  auto scene = CharacterScene::create(rig);
  REQUIRE(scene.ok());
  SceneRenderer renderer;
  (*scene)->add_to(renderer);
  (*scene)->skeleton_pass().enabled = false;
  (*scene)->grid_pass().enabled = false;
  OrbitCamera camera;
  (*scene)->frame_camera(camera, 1.0f);
  auto target = RenderTarget::create(128, 128);
  REQUIRE(target.ok());
  const auto frame = [&](float weight) {
    Pose pose = bind_pose(rig.skeleton);
    pose.weights.assign(236, 0.0f);
    for (int m = 20; m < 36; ++m) pose.weights[m] = weight;  // group 1: up to 16 x 0.02 m per axis
    REQUIRE((*scene)->set_pose(pose).ok());
    target->bind();
    renderer.render(camera, 128, 128, 1.0f, 0.0);
    REQUIRE(check_gl("frame").ok());
    return target->read_pixels();
  };
  const Image rest = frame(0.0f), morphed = frame(3.0f), rest_again = frame(0.0f);
  CHECK(rest_again.rgba == rest.rgba);
  int changed = 0;
  for (size_t i = 0; i < rest.rgba.size(); i += 4) changed += rest.rgba[i + 1] != morphed.rgba[i + 1];
  CHECK(changed > 100);
}

namespace {

// GPU against CPU on an imported character with morph targets: the bind pose at the default weights, and
// per clip the start, middle and end with the clip's weights, and random weights on a clip pose; the worst
// as a fraction of the bind diagonal.
void check_imported_morphs(const std::filesystem::path& path) {
  auto rig = io::import_gltf(path.string());
  INFO(path.string() << ": " << rig.error());
  REQUIRE(rig.ok());
  REQUIRE(rig->mesh.vertex_count() > 0);
  const int channels = rig->mesh.morph_channel_count();
  REQUIRE(channels > 0);  // the importer reads morph targets (issue 18)
  const double diagonal = bind_diagonal(rig->mesh);
  std::vector<Pose> poses{bind_pose(rig->skeleton)};
  for (const Clip& clip : rig->clips)
    for (double f : {0.0, 0.5, 1.0}) {
      Pose p = sample_clip(rig->skeleton, clip, f * clip.duration);
      sample_clip_weights(rig->mesh.morphs, clip, f * clip.duration, p.weights);
      poses.push_back(std::move(p));
    }
  for (unsigned seed : {5u, 6u}) {
    Pose p = poses.back();
    p.weights = random_morph_weights(channels, seed);
    poses.push_back(std::move(p));
  }
  double worst = 0, worst_normal = 0, moved = 0;
  for (const Pose& pose : poses) {
    const MorphDiff d = compare_morph_gpu_cpu(*rig, pose);
    worst = std::max(worst, d.position);
    worst_normal = std::max(worst_normal, d.normal);
    moved = std::max(moved, d.moved);
  }
  WARN(path.filename().string() << ": " << channels << " morph targets in " << rig->mesh.morphs.size() << " groups, "
                                << poses.size() << " poses, max GPU-CPU vertex distance " << worst << " ("
                                << worst / diagonal << " of the bind diagonal " << diagonal
                                << "), max normal difference " << worst_normal << ", morphs moved vertices up to "
                                << moved / diagonal << " of the diagonal");
  CHECK(moved > 1e-3 * diagonal);
  CHECK(worst <= 1e-5 * diagonal);
  CHECK(worst_normal < 1e-3);
}

}  // namespace

TEST_CASE("GPU morph + skin matches the CPU reference on the demo face", "[render][morph]") {
  const auto face = test::source_dir() / "assets" / "face.glb";
  if (!std::filesystem::exists(face)) TANGIBLE_SKIP(face.string() << " is not generated yet");
  test::gl_context();
  check_imported_morphs(face);
}

TEST_CASE("GPU morph + skin matches the CPU reference on every corpus model with morph targets",
          "[render][morph][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  test::gl_context();
  for (const char* model : {"RobotExpressive/RobotExpressive.glb", "bad-inputs/AnimatedMorphCube_noskin/AnimatedMorphCube.glb"}) {
    INFO(model);
    check_imported_morphs(test::corpus_dir() / model);
  }
}

namespace {

// Pictures of `rig`'s morphed vertices (framed on them), all weights 0 and then target 0 at 1, written to
// the scratch folder `name`: they must differ, and only inside the screen rectangle of the morphed vertices.
void check_two_expressions(const std::filesystem::path& path, const std::string& name) {
  auto rig = io::import_gltf(path.string());
  INFO(path.string() << ": " << rig.error());
  REQUIRE(rig.ok());
  const int channels = rig->mesh.morph_channel_count();
  REQUIRE(channels > 0);
  auto scene = CharacterScene::create(*rig);
  REQUIRE(scene.ok());
  SceneRenderer renderer;
  (*scene)->add_to(renderer);
  (*scene)->skeleton_pass().enabled = false;
  Eigen::RowVector3f lo = Eigen::RowVector3f::Constant(1e30f), hi = -lo;
  for (const MorphGroup& g : rig->mesh.morphs) {
    lo = lo.cwiseMin(rig->mesh.positions.middleRows(g.first_vertex, g.vertex_count).colwise().minCoeff());
    hi = hi.cwiseMax(rig->mesh.positions.middleRows(g.first_vertex, g.vertex_count).colwise().maxCoeff());
  }
  OrbitCamera camera;
  camera.yaw = 0.3f;
  camera.pitch = 0.1f;
  camera.frame(glm::vec3(lo.x(), lo.y(), lo.z()), glm::vec3(hi.x(), hi.y(), hi.z()), 1.0f);
  const int size = 320;
  const glm::mat4 view_projection = camera.projection(1.0f) * camera.view();
  auto target = RenderTarget::create(size, size, 4);
  REQUIRE(target.ok());
  const auto dir = test::scratch_dir(name);
  // The screen rectangle (pixels, rows from the top) of the morphed vertices in both settings.
  int x0 = size, y0 = size, x1 = -1, y1 = -1;
  std::vector<Image> images;
  for (int setting = 0; setting < 2; ++setting) {
    Pose pose = bind_pose(rig->skeleton);
    pose.weights.assign(channels, 0.0f);
    if (setting == 1) pose.weights[0] = 1.0f;
    REQUIRE((*scene)->set_pose(pose).ok());
    target->bind();
    renderer.render(camera, size, size, 1.0f, 0.0);
    REQUIRE(check_gl("frame").ok());
    images.push_back(target->read_pixels());
    const auto file = dir / (name + "_" + std::to_string(setting) + ".png");
    REQUIRE(write_png(file.string(), images.back()).ok());
    WARN("wrote " << file.string() << " (" << rig->mesh.morphs[0].targets[0].name << " = " << pose.weights[0] << ")");
    MorphRows p, n;
    cpu_morph_and_skin(*rig, pose, p, n);
    for (const MorphGroup& g : rig->mesh.morphs)
      for (int v = g.first_vertex; v < g.first_vertex + g.vertex_count; ++v) {
        const glm::vec4 c = view_projection * glm::vec4(p(v, 0), p(v, 1), p(v, 2), 1.0f);
        const int x = static_cast<int>(std::floor((c.x / c.w * 0.5f + 0.5f) * size));
        const int y = static_cast<int>(std::floor((0.5f - c.y / c.w * 0.5f) * size));
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
  }
  int changed = 0, changed_outside = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const size_t i = 4 * (static_cast<size_t>(y) * size + x);
      int d = 0;
      for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(images[0].rgba[i + c] - images[1].rgba[i + c]));
      if (d <= 2) continue;
      ++changed;
      changed_outside += x < x0 - 2 || x > x1 + 2 || y < y0 - 2 || y > y1 + 2;
    }
  WARN(name << ": " << changed << " of " << size * size << " pixels changed, " << changed_outside
            << " outside the morphed vertices' rectangle (" << x0 << ", " << y0 << ") - (" << x1 << ", " << y1 << ")");
  CHECK(changed > size * size / 200);
  CHECK(changed_outside == 0);
}

}  // namespace

TEST_CASE("the corpus RobotExpressive at two expressions: the face changes, the rest does not",
          "[render][morph][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  test::gl_context();
  check_two_expressions(test::corpus_dir() / "RobotExpressive/RobotExpressive.glb", "robot_expression");
}

TEST_CASE("the demo face at two expressions: the face changes, the rest does not", "[render][morph]") {
  const auto face = test::source_dir() / "assets" / "face.glb";
  if (!std::filesystem::exists(face)) TANGIBLE_SKIP(face.string() << " is not generated yet");
  test::gl_context();
  check_two_expressions(face, "face_expression");
}
