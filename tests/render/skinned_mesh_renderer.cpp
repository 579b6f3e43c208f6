// GPU skinning (SkinnedMeshRenderer, transform feedback) against core::linear_blend_skinning, on a rig
// built in code and (tagged [corpus]) on every corpus model; and offscreen drawing.
#include "render/skinned_mesh_renderer.h"

#include <memory>
#include <numbers>

#include "core/rig/clip_sampling.h"
#include "core/rig/skinning.h"
#include "io/gltf_import.h"
#include "render/character_scene.h"
#include "render/image_io.h"
#include "gl_context.h"
#include "render/offscreen_context.h"
#include "render/render_target.h"
#include "render/scene_renderer.h"
#include "synthetic_rig.h"
#include "textured_quad_rig.h"
#include "test_support.h"

using namespace tangible;
using namespace tangible::render;

namespace {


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
  OffscreenContext& ctx = test::gl_context();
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
  test::gl_context();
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
  test::gl_context();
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
  test::gl_context();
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
  test::gl_context();
  CHECK_FALSE(RenderTarget::create(0, 10).ok());
  CHECK_FALSE(RenderTarget::create(10, -1).ok());
  CHECK_FALSE(write_png("/nonexistent-folder/x.png", Image{2, 2, std::vector<uint8_t>(16, 0)}).ok());
  CHECK_FALSE(write_png("/tmp/x.png", Image{2, 2, std::vector<uint8_t>(3, 0)}).ok());
  CHECK_FALSE(read_png("/nonexistent-folder/x.png").ok());
}

TEST_CASE("GPU skinning matches CPU skinning on every corpus model", "[render][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  test::gl_context();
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

// ---- Base colour: textures, factors, vertex colours, alpha modes, sidedness -----------------------------

namespace {

using Pixel = std::array<int, 3>;

Pixel pixel_at(const Image& image, int x, int y) {
  const uint8_t* p = image.rgba.data() + 4 * (static_cast<size_t>(y) * image.width + x);
  return {p[0], p[1], p[2]};
}

int pixel_difference(const Pixel& a, const Pixel& b) {
  int d = 0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(a[c] - b[c]));
  return d;
}

// The mesh alone (no grid, no skeleton) through a SceneRenderer as the window draws it, 64 x 64 pixels,
// seen from +Z (yaw 0) or from -Z (yaw pi), 3 units away: the unit quad covers pixels ~3..61.
Image render_mesh_only(const Rig& rig, float yaw = 0.0f) {
  auto mesh = SkinnedMeshRenderer::create(rig.mesh, rig.skeleton.joint_count());
  INFO(mesh.error());
  REQUIRE(mesh.ok());
  auto pass = std::make_shared<MeshPass>();
  pass->mesh = std::move(*mesh);
  SceneRenderer renderer;
  renderer.add_pass(pass);
  OrbitCamera camera;
  camera.target = glm::vec3(0.0f);
  camera.yaw = yaw;
  camera.pitch = 0.0f;
  camera.distance = 3.0f;
  auto target = RenderTarget::create(64, 64);
  REQUIRE(target.ok());
  target->bind();
  renderer.render(camera, 64, 64, 1.0f, 0.0);
  REQUIRE(check_gl("frame").ok());
  return target->read_pixels();
}

// The clear colour of SceneRenderer as bytes.
Pixel background_pixel() {
  const glm::vec4 c = SceneRenderer().clear_color;
  return {int(std::lround(c.r * 255)), int(std::lround(c.g * 255)), int(std::lround(c.b * 255))};
}

// Quadrant centres (pixels) and the texel of the 2 x 2 image each shows from the front.
constexpr int kQuadrantX[4] = {16, 48, 16, 48}, kQuadrantY[4] = {16, 16, 48, 48};
const std::vector<std::array<uint8_t, 4>> kTexels = {
    {200, 60, 30, 255}, {40, 180, 90, 255}, {70, 90, 220, 255}, {230, 210, 40, 255}};

TextureSampler nearest_sampler() {
  TextureSampler s;
  s.mag_filter = s.min_filter = TextureFilter::kNearest;
  s.min_mipmap = TextureMipmap::kNone;
  return s;
}

Rig textured_quad(const std::vector<std::array<uint8_t, 4>>& texels, float uv_max = 1.0f) {
  Rig rig = test::make_textured_quad_rig(uv_max);
  rig.mesh.images.push_back(test::make_image_2x2(texels));
  rig.mesh.parts[0].base_color_image = 0;
  rig.mesh.parts[0].base_color_sampler = nearest_sampler();
  return rig;
}

// The same quad without a texture, its factor the texel's colour decoded from sRGB.
Rig flat_quad(const std::array<uint8_t, 4>& texel) {
  Rig rig = test::make_textured_quad_rig();
  rig.mesh.parts[0].base_color = Eigen::Vector4f(test::srgb_byte_to_linear(texel[0]), test::srgb_byte_to_linear(texel[1]),
                                                 test::srgb_byte_to_linear(texel[2]), 1.0f);
  return rig;
}

}  // namespace

TEST_CASE("skinned mesh renderer rejects inconsistent looks", "[render]") {
  test::gl_context();
  Rig rig = textured_quad(kTexels);
  SECTION("texture coordinates for some vertices only") {
    rig.mesh.texcoords.resize(3, 2);
    auto r = SkinnedMeshRenderer::create(rig.mesh, 1);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error(), Catch::Contains("texture coordinates"));
  }
  SECTION("colours for some vertices only") {
    rig.mesh.colors.setOnes(5, 4);
    CHECK_FALSE(SkinnedMeshRenderer::create(rig.mesh, 1).ok());
  }
  SECTION("image index beyond the images") {
    rig.mesh.parts[0].base_color_image = 1;
    auto r = SkinnedMeshRenderer::create(rig.mesh, 1);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error(), Catch::Contains("uses image 1"));
  }
  SECTION("image with too few bytes") {
    rig.mesh.images[0].rgba.resize(12);
    CHECK_FALSE(SkinnedMeshRenderer::create(rig.mesh, 1).ok());
  }
}

TEST_CASE("a base colour texture is sampled as sRGB at the texture coordinates and lit in linear", "[render]") {
  test::gl_context();
  const Image textured = render_mesh_only(textured_quad(kTexels));
  Rig white = test::make_textured_quad_rig();
  const Image untextured = render_mesh_only(white);
  for (int q = 0; q < 4; ++q) {
    INFO("quadrant " << q);
    const Pixel got = pixel_at(textured, kQuadrantX[q], kQuadrantY[q]);
    // The texel, decoded from sRGB, lights exactly like a base colour factor of that linear colour.
    const Pixel want = pixel_at(render_mesh_only(flat_quad(kTexels[q])), kQuadrantX[q], kQuadrantY[q]);
    CHECK(pixel_difference(got, want) <= 2);
    // Not the white mannequin, and not the texel read as linear values.
    CHECK(pixel_difference(got, pixel_at(untextured, kQuadrantX[q], kQuadrantY[q])) > 40);
    Rig as_linear = test::make_textured_quad_rig();
    as_linear.mesh.parts[0].base_color =
        Eigen::Vector4f(kTexels[q][0] / 255.0f, kTexels[q][1] / 255.0f, kTexels[q][2] / 255.0f, 1.0f);
    CHECK(pixel_difference(got, pixel_at(render_mesh_only(as_linear), kQuadrantX[q], kQuadrantY[q])) > 20);
  }
}

TEST_CASE("the base colour factor and vertex colours multiply the texture", "[render]") {
  test::gl_context();
  const Eigen::Vector4f factor(0.5f, 0.8f, 0.3f, 1.0f), vertex(0.9f, 0.4f, 1.0f, 1.0f);
  Rig rig = textured_quad(kTexels);
  rig.mesh.parts[0].base_color = factor;
  rig.mesh.colors.resize(4, 4);
  rig.mesh.colors.rowwise() = vertex.transpose();
  const Image image = render_mesh_only(rig);
  for (int q = 0; q < 4; ++q) {
    INFO("quadrant " << q);
    Rig flat = flat_quad(kTexels[q]);
    flat.mesh.parts[0].base_color = flat.mesh.parts[0].base_color.cwiseProduct(factor).cwiseProduct(vertex);
    CHECK(pixel_difference(pixel_at(image, kQuadrantX[q], kQuadrantY[q]),
                           pixel_at(render_mesh_only(flat), kQuadrantX[q], kQuadrantY[q])) <= 2);
  }
}

TEST_CASE("texture wrap modes repeat or clamp coordinates beyond 1", "[render]") {
  test::gl_context();
  // Texture coordinates 0..2 across the quad: columns at u = 0.2, 0.7 read texels 0 and 1, u = 1.3 reads
  // texel 0 again when repeating and the last column when clamped.
  const Image reference = render_mesh_only(textured_quad(kTexels));
  const Pixel a = pixel_at(reference, kQuadrantX[0], kQuadrantY[0]), b = pixel_at(reference, kQuadrantX[1], kQuadrantY[1]);
  const auto nearest_is_a = [&](const Pixel& p) { return pixel_difference(p, a) < pixel_difference(p, b); };
  Rig repeat = textured_quad(kTexels, 2.0f);
  Rig clamp = repeat;
  clamp.mesh.parts[0].base_color_sampler.wrap_s = TextureWrap::kClampToEdge;
  const Image repeated = render_mesh_only(repeat), clamped = render_mesh_only(clamp);
  CHECK(nearest_is_a(pixel_at(repeated, 8, 8)));
  CHECK_FALSE(nearest_is_a(pixel_at(repeated, 24, 8)));
  CHECK(nearest_is_a(pixel_at(repeated, 40, 8)));
  CHECK_FALSE(nearest_is_a(pixel_at(clamped, 40, 8)));
  CHECK_FALSE(nearest_is_a(pixel_at(clamped, 56, 8)));
}

TEST_CASE("alpha modes: OPAQUE ignores alpha, MASK cuts at the cutoff, BLEND blends", "[render]") {
  test::gl_context();
  std::vector<std::array<uint8_t, 4>> texels = kTexels;
  texels[0][3] = 0;
  texels[1][3] = 128;
  texels[3][3] = 200;
  const Pixel bg = background_pixel();
  Rig rig = textured_quad(texels);
  const Image opaque = render_mesh_only(rig);
  rig.mesh.parts[0].alpha_mode = AlphaMode::kMask;
  rig.mesh.parts[0].alpha_cutoff = 0.6f;
  const Image masked = render_mesh_only(rig);
  rig.mesh.parts[0].alpha_mode = AlphaMode::kBlend;
  const Image blended = render_mesh_only(rig);
  const auto at = [](const Image& im, int q) { return pixel_at(im, kQuadrantX[q], kQuadrantY[q]); };
  CHECK(pixel_difference(at(opaque, 0), bg) > 40);  // alpha 0 still drawn
  CHECK(pixel_difference(at(masked, 0), bg) <= 1);
  CHECK(pixel_difference(at(masked, 1), bg) <= 1);  // alpha 0.5 < 0.6
  CHECK(pixel_difference(at(masked, 2), at(opaque, 2)) <= 1);
  CHECK(pixel_difference(at(masked, 3), at(opaque, 3)) <= 1);  // alpha 0.78: drawn fully opaque
  CHECK(pixel_difference(at(blended, 0), bg) <= 1);
  CHECK(pixel_difference(at(blended, 2), at(opaque, 2)) <= 1);
  const Pixel half = at(blended, 1), full = at(opaque, 1);
  for (int c = 0; c < 3; ++c) CHECK(std::abs(half[c] - (bg[c] + (full[c] - bg[c]) * 128.0 / 255.0)) <= 2.0);
}

TEST_CASE("doubleSided: see-through parts are culled as glTF says, opaque open sheets show both sides", "[render]") {
  test::gl_context();
  const Pixel bg = background_pixel();
  Rig rig = textured_quad(kTexels);  // all texels opaque, so MASK and BLEND draw the same colours
  const auto visible_from_behind = [&](AlphaMode mode, bool double_sided) {
    rig.mesh.parts[0].alpha_mode = mode;
    rig.mesh.parts[0].alpha_cutoff = 0.1f;
    rig.mesh.parts[0].double_sided = double_sided;
    return pixel_difference(pixel_at(render_mesh_only(rig, static_cast<float>(std::numbers::pi)), 16, 16), bg) > 20;
  };
  CHECK(visible_from_behind(AlphaMode::kOpaque, false));  // generous: badly wound files still show
  CHECK(visible_from_behind(AlphaMode::kOpaque, true));
  CHECK_FALSE(visible_from_behind(AlphaMode::kMask, false));
  CHECK(visible_from_behind(AlphaMode::kMask, true));
  CHECK_FALSE(visible_from_behind(AlphaMode::kBlend, false));
  CHECK(visible_from_behind(AlphaMode::kBlend, true));
}

TEST_CASE("closed pieces are culled only when opaque, double-sided blending draws back faces first", "[render]") {
  test::gl_context();
  // A closed cube, outward wound.
  Rig rig = test::make_textured_quad_rig();
  SkinnedMesh& m = rig.mesh;
  m.positions.resize(8, 3);
  for (int v = 0; v < 8; ++v) m.positions.row(v) << float(v & 1), float((v >> 1) & 1), float((v >> 2) & 1);
  m.normals = m.positions;
  m.joints.setZero(8, kMaxInfluences);
  m.weights.setZero(8, kMaxInfluences);
  m.weights.col(0).setOnes();
  m.texcoords.setZero(8, 2);
  m.indices = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  m.parts[0].index_count = 36;
  const auto make = [&]() {
    auto r = SkinnedMeshRenderer::create(m, 1);
    REQUIRE(r.ok());
    return std::move(*r);
  };
  CHECK(make().culled_triangle_count() == 12);
  m.parts[0].alpha_mode = AlphaMode::kMask;
  m.parts[0].double_sided = true;
  CHECK(make().culled_triangle_count() == 0);  // the inside shows through the holes
  m.parts[0].alpha_mode = AlphaMode::kBlend;
  CHECK(make().draw_call_count() == 2);
}

namespace {

// The mesh alone (grid and skeleton off) of `rig` framed from the default angle, `w` x `h` pixels.
Image render_character(const Rig& rig, int w, int h) {
  auto scene = CharacterScene::create(rig);
  INFO(scene.error());
  REQUIRE(scene.ok());
  SceneRenderer renderer;
  (*scene)->add_to(renderer);
  (*scene)->skeleton_pass().enabled = false;
  (*scene)->grid_pass().enabled = false;
  OrbitCamera camera;
  (*scene)->frame_camera(camera, static_cast<float>(w) / h);
  auto target = RenderTarget::create(w, h);
  REQUIRE(target.ok());
  target->bind();
  renderer.render(camera, w, h, 1.0f, 0.0);
  REQUIRE(check_gl("frame").ok());
  return target->read_pixels();
}

float srgb_to_linear(int c) { return test::srgb_byte_to_linear(static_cast<uint8_t>(std::clamp(c, 0, 255))); }
int linear_to_srgb_byte(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  const double s = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
  return static_cast<int>(std::lround(255.0 * s));
}

// How a textured frame's colours relate to its texture. `plain` is the same frame with every texture
// removed (base colour factor only); a pixel's material colour is estimated as textured / plain in linear
// (exact for the diffuse and ambient terms; the small specular term pulls it towards white).
struct TextureEvidence {
  int mesh_pixels = 0;         // pixels the plain mesh covers
  double from_texture = 0;     // fraction whose estimated colour is within 24/255 of some texel's colour
  double orange = 0;           // fraction whose estimated colour is orange (the Fox's fur)
  double plain_orange = 0;     // the same in the plain frame
};

TextureEvidence texture_evidence(const Image& textured, const Image& plain, const MeshImage& texture) {
  // Distinct texel colours (sRGB bytes, quantised to 16 levels to keep the list short; the centre of
  // each cell stands for it).
  std::vector<Pixel> palette;
  {
    std::vector<char> seen(4096, 0);
    for (size_t i = 0; i < texture.rgba.size(); i += 4) {
      const int code = (texture.rgba[i] >> 4) << 8 | (texture.rgba[i + 1] >> 4) << 4 | (texture.rgba[i + 2] >> 4);
      if (!seen[code]) palette.push_back({(code >> 8) * 16 + 8, ((code >> 4) & 15) * 16 + 8, (code & 15) * 16 + 8});
      seen[code] = 1;
    }
  }
  const Pixel bg = background_pixel();
  const auto is_orange = [](const Pixel& p) { return p[0] > 150 && p[0] - p[2] > 90 && p[1] - p[2] > 30; };
  TextureEvidence e;
  int matched = 0, orange = 0, plain_orange = 0;
  for (int y = 0; y < plain.height; ++y)
    for (int x = 0; x < plain.width; ++x) {
      const Pixel p = pixel_at(plain, x, y), t = pixel_at(textured, x, y);
      if (pixel_difference(p, bg) <= 24) continue;
      ++e.mesh_pixels;
      Pixel estimate;
      for (int c = 0; c < 3; ++c)
        estimate[c] = linear_to_srgb_byte(srgb_to_linear(t[c]) / std::max(srgb_to_linear(p[c]), 1e-4f));
      int best = 255;
      for (const Pixel& q : palette) best = std::min(best, pixel_difference(estimate, q));
      matched += best <= 24;
      orange += is_orange(estimate);
      plain_orange += is_orange(p);
    }
  const double n = std::max(e.mesh_pixels, 1);
  e.from_texture = matched / n;
  e.orange = orange / n;
  e.plain_orange = plain_orange / n;
  return e;
}

}  // namespace

TEST_CASE("the corpus Fox is drawn with its texture's colours, not as a white mannequin", "[render][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  test::gl_context();
  auto rig = io::import_gltf((test::corpus_dir() / "KhronosFox/Fox.glb").string());
  INFO(rig.error());
  REQUIRE(rig.ok());
  CHECK(rig->report.warnings.empty());
  REQUIRE(rig->mesh.images.size() == 1);  // the PNG in a GLB buffer view
  CHECK(rig->mesh.images[0].width == 1024);
  REQUIRE(rig->mesh.parts.size() == 1);
  CHECK(rig->mesh.parts[0].base_color_image == 0);
  REQUIRE(rig->mesh.texcoords.rows() == rig->mesh.vertex_count());
  Rig plain = *rig;
  for (MeshPart& part : plain.mesh.parts) part.base_color_image = -1;
  const int w = 320, h = 240;
  const Image textured = render_character(*rig, w, h), untextured = render_character(plain, w, h);
  const auto dir = test::scratch_dir("fox_texture");
  REQUIRE(write_png((dir / "fox_textured.png").string(), textured).ok());
  REQUIRE(write_png((dir / "fox_untextured.png").string(), untextured).ok());
  const TextureEvidence e = texture_evidence(textured, untextured, rig->mesh.images[0]);
  WARN("Fox: " << e.mesh_pixels << " mesh pixels, " << e.from_texture * 100 << "% coloured as a texel, "
               << e.orange * 100 << "% orange (untextured: " << e.plain_orange * 100 << "%)");
  CHECK(e.mesh_pixels > w * h / 20);
  CHECK(e.from_texture > 0.9);
  CHECK(e.orange > 0.3);
  CHECK(e.plain_orange == 0.0);
}
