// GPU skinning (SkinnedMeshRenderer, transform feedback) against core::linear_blend_skinning, on a rig
// built in code and (tagged [corpus]) on every corpus model; and offscreen drawing.
#include "render/skinned_mesh_renderer.h"

#include "core/rig/clip_sampling.h"
#include "core/rig/skinning.h"
#include "io/gltf_import.h"
#include "render/character_scene.h"
#include "render/image_io.h"
#include "render/offscreen_context.h"
#include "render/render_target.h"
#include "render/scene_renderer.h"
#include "synthetic_rig.h"
#include "test_support.h"

using namespace tangible;
using namespace tangible::render;

namespace {

OffscreenContext& context() {
  static auto ctx = OffscreenContext::create();
  if (!ctx) FAIL(ctx.error());
  return **ctx;
}

// Max distance between GPU and CPU skinned positions, and max normal angle difference (radians).
struct SkinDiff {
  double position = 0, normal = 0;
};

SkinDiff compare_gpu_cpu(const Rig& rig, const Pose& pose) {
  Matrix4dVector bind_world, world, skin;
  forward_kinematics(rig.skeleton, bind_pose(rig.skeleton), bind_world);
  forward_kinematics(rig.skeleton, pose, world);
  skinning_matrices(world, bind_world, skin);
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> cpu_p, cpu_n, gpu_p, gpu_n;
  linear_blend_skinning(rig.mesh, skin, cpu_p, &cpu_n);
  auto renderer = SkinnedMeshRenderer::create(rig.mesh, rig.skeleton.joint_count());
  REQUIRE(renderer.ok());
  REQUIRE(renderer->set_skin(skin).ok());
  const Status gpu = renderer->skin_on_gpu(gpu_p, gpu_n);
  INFO(gpu.error());
  REQUIRE(gpu.ok());
  REQUIRE(gpu_p.rows() == cpu_p.rows());
  SkinDiff d;
  d.position = (gpu_p - cpu_p).rowwise().norm().maxCoeff();
  d.normal = (gpu_n - cpu_n).rowwise().norm().maxCoeff();  // chord ~ angle for small differences
  return d;
}

}  // namespace

TEST_CASE("offscreen context gives OpenGL 3.3 core", "[render]") {
  OffscreenContext& ctx = context();
  REQUIRE(ctx.make_current().ok());
  GLint major = 0, minor = 0, profile = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  INFO(ctx.description());
  CHECK(major * 10 + minor >= 33);
  CHECK((profile & GL_CONTEXT_CORE_PROFILE_BIT) != 0);
}

TEST_CASE("skinned mesh renderer rejects inconsistent meshes", "[render]") {
  context();
  Rig rig = test::make_tube_rig();
  SECTION("no joints") { CHECK_FALSE(SkinnedMeshRenderer::create(rig.mesh, 0).ok()); }
  SECTION("joint index beyond the skeleton") {
    rig.mesh.joints(5, 0) = 200;
    auto r = SkinnedMeshRenderer::create(rig.mesh, rig.skeleton.joint_count());
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error(), Catch::Contains("vertex 5"));
  }
  SECTION("index beyond the vertices") {
    rig.mesh.indices[3] = 100000;
    CHECK_FALSE(SkinnedMeshRenderer::create(rig.mesh, rig.skeleton.joint_count()).ok());
  }
  SECTION("normals missing") {
    rig.mesh.normals.resize(3, 3);
    CHECK_FALSE(SkinnedMeshRenderer::create(rig.mesh, rig.skeleton.joint_count()).ok());
  }
  SECTION("wrong number of skinning matrices") {
    auto r = SkinnedMeshRenderer::create(rig.mesh, rig.skeleton.joint_count());
    REQUIRE(r.ok());
    CHECK_FALSE(r->set_skin(Matrix4dVector(3, Eigen::Matrix4d::Identity())).ok());
  }
}

TEST_CASE("GPU skinning matches CPU skinning on a synthetic tube with 8 influences", "[render]") {
  context();
  const Rig rig = test::make_tube_rig();
  int max_used = 0;
  for (int v = 0; v < rig.mesh.vertex_count(); ++v)
    max_used = std::max(max_used, int((rig.mesh.weights.row(v).array() > 0).count()));
  REQUIRE(max_used > 4);  // the second influence set is exercised
  const SkinDiff bind = compare_gpu_cpu(rig, bind_pose(rig.skeleton));
  CHECK(bind.position < 1e-5);
  const SkinDiff bent = compare_gpu_cpu(rig, test::bent_pose(rig.skeleton, 0.3, 0.4));
  CHECK(bent.position < 1e-5);  // ~2 m tube: float rounding only
  CHECK(bent.normal < 1e-4);
  // And the pose really moved the mesh (so the comparison is not between two bind poses).
  Matrix4dVector bw, w, skin;
  forward_kinematics(rig.skeleton, bind_pose(rig.skeleton), bw);
  forward_kinematics(rig.skeleton, test::bent_pose(rig.skeleton, 0.3, 0.4), w);
  skinning_matrices(w, bw, skin);
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> p;
  linear_blend_skinning(rig.mesh, skin, p, nullptr);
  CHECK((p - rig.mesh.positions).rowwise().norm().maxCoeff() > 0.3);
}

TEST_CASE("an offscreen frame of a character is a non-trivial image", "[render]") {
  context();
  const Rig rig = test::make_tube_rig();
  auto scene = CharacterScene::create(rig);
  REQUIRE(scene.ok());
  REQUIRE((*scene)->set_pose(test::bent_pose(rig.skeleton, 0.25, 0.0)).ok());
  SceneRenderer renderer;
  (*scene)->add_to(renderer);
  OrbitCamera camera;
  (*scene)->frame_camera(camera);
  auto target = RenderTarget::create(320, 240);
  REQUIRE(target.ok());
  target->bind();
  renderer.render(camera, 320, 240, 1.0f, 0.0);
  REQUIRE(check_gl("frame").ok());
  const Image image = target->read_pixels();
  const ImageStats stats = image_stats(image);
  CHECK(stats.non_background > 0.03);
  CHECK(stats.distinct_colors > 20);
  // The tube's green must appear (the mesh pass drew, not only the overlay).
  int green = 0;
  for (size_t i = 0; i < image.rgba.size(); i += 4)
    green += image.rgba[i + 1] > image.rgba[i] + 40 && image.rgba[i + 1] > image.rgba[i + 2] + 40;
  CHECK(green > 500);
  const auto path = test::scratch_dir("render_frame") / "tube.png";
  REQUIRE(write_png(path.string(), image).ok());
  auto back = read_png(path.string());
  REQUIRE(back.ok());
  CHECK(back->rgba == image.rgba);
}

TEST_CASE("render target and PNG errors are values", "[render]") {
  context();
  CHECK_FALSE(RenderTarget::create(0, 10).ok());
  CHECK_FALSE(RenderTarget::create(10, -1).ok());
  CHECK_FALSE(write_png("/nonexistent-folder/x.png", Image{2, 2, std::vector<uint8_t>(16, 0)}).ok());
  CHECK_FALSE(write_png("/tmp/x.png", Image{2, 2, std::vector<uint8_t>(3, 0)}).ok());
  CHECK_FALSE(read_png("/nonexistent-folder/x.png").ok());
}

TEST_CASE("GPU skinning matches CPU skinning on every corpus model", "[render][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  context();
  const char* models[] = {"KhronosFox/Fox.glb",
                          "QuaterniusHorse/Horse.glb",
                          "QuaterniusWolf/Wolf.glb",
                          "QuaterniusDragon/Dragon.glb",
                          "QuaterniusSnake/Snake.glb",
                          "QuaterniusApatosaurus/Apatosaurus.glb",
                          "RobotExpressive/RobotExpressive.glb",
                          "RiggedFigure/RiggedFigure.glb",
                          "RiggedSimple/RiggedSimple.glb"};
  for (const char* model : models) {
    const auto path = test::corpus_dir() / model;
    auto rig = io::import_gltf(path.string());
    INFO(model << ": " << rig.error());
    REQUIRE(rig.ok());
    REQUIRE(rig->mesh.vertex_count() > 0);
    // The size unit: the mesh's bind box diagonal; GPU floats should agree to ~1e-5 of it.
    const double diagonal =
        (rig->mesh.positions.colwise().maxCoeff() - rig->mesh.positions.colwise().minCoeff()).cast<double>().norm();
    double worst = 0, worst_normal = 0;
    int poses = 0;
    // The bind pose and, per clip, the start, middle and end.
    std::vector<Pose> test_poses{bind_pose(rig->skeleton)};
    for (const Clip& clip : rig->clips)
      for (double f : {0.0, 0.5, 1.0}) test_poses.push_back(sample_clip(rig->skeleton, clip, f * clip.duration));
    for (const Pose& pose : test_poses) {
      const SkinDiff d = compare_gpu_cpu(*rig, pose);
      worst = std::max(worst, d.position);
      worst_normal = std::max(worst_normal, d.normal);
      ++poses;
    }
    WARN(model << ": " << poses << " poses, max GPU-CPU vertex distance " << worst << " (" << worst / diagonal
               << " of the diagonal " << diagonal << "), max normal difference " << worst_normal);
    CHECK(worst <= 1e-5 * diagonal + 1e-6);
    CHECK(worst_normal < 1e-3);
  }
}
