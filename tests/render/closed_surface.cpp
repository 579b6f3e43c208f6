// triangle_closure (which triangles may be back-face culled) on hand-built solids and sheets, and on every corpus
// model: a frame drawn with culling must look like the same frame drawn two-sided.
#include "render/closed_surface.h"

#include <cmath>

#include "core/rig/clip_sampling.h"
#include "io/gltf_import.h"
#include "render/character_scene.h"
#include "gl_context.h"
#include "render/offscreen_context.h"
#include "render/render_target.h"
#include "render/scene_renderer.h"
#include "test_support.h"

using namespace tangible;
using namespace tangible::render;

namespace {

using Positions = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct Soup {
  Positions positions;
  std::vector<uint32_t> indices;
  // The closure all triangles share, or kOpen when they differ (then `mixed` says so).
  SurfaceClosure closure(bool* mixed = nullptr) const {
    const std::vector<SurfaceClosure> c = triangle_closure(positions, indices);
    REQUIRE(c.size() == indices.size() / 3);
    bool differ = false;
    for (SurfaceClosure x : c) differ |= x != c.front();
    if (mixed) *mixed = differ;
    return c.empty() || differ ? SurfaceClosure::kOpen : c.front();
  }
};

// Unit cube at `offset`, counter-clockwise seen from outside. `split_faces`: every face has its own four
// vertices (as files store flat-shaded or UV-seamed meshes), so the welding by position is exercised.
void add_cube(Soup& s, const Eigen::Vector3f& offset, bool split_faces) {
  const float c[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
  const auto base = static_cast<uint32_t>(s.positions.rows());
  const auto add_vertex = [&](int corner) {
    s.positions.conservativeResize(s.positions.rows() + 1, 3);
    s.positions.row(s.positions.rows() - 1) = Eigen::Vector3f(c[corner][0], c[corner][1], c[corner][2]) + offset;
    return static_cast<uint32_t>(s.positions.rows() - 1);
  };
  if (!split_faces)
    for (int k = 0; k < 8; ++k) add_vertex(k);
  for (const auto& q : quads) {
    uint32_t v[4];
    for (int k = 0; k < 4; ++k) v[k] = split_faces ? add_vertex(q[k]) : base + static_cast<uint32_t>(q[k]);
    s.indices.insert(s.indices.end(), {v[0], v[1], v[2], v[0], v[2], v[3]});
  }
}

Soup cube(bool split_faces = false) {
  Soup s;
  add_cube(s, Eigen::Vector3f::Zero(), split_faces);
  return s;
}

void flip(Soup& s, size_t first_triangle, size_t triangle_count) {
  for (size_t t = first_triangle; t < first_triangle + triangle_count; ++t)
    std::swap(s.indices[3 * t + 1], s.indices[3 * t + 2]);
}


}  // namespace

TEST_CASE("triangle_closure: bad ranges, sheets, holes and mixed winding stay two-sided", "[render]") {
  SECTION("empty, a lone triangle, or an index out of range") {
    const Soup s = cube();
    CHECK(triangle_closure(s.positions, {}).empty());
    CHECK(triangle_closure(s.positions, {0, 1, 2}) == std::vector<SurfaceClosure>{SurfaceClosure::kOpen});
    Soup bad = s;
    bad.indices[4] = 99;
    bool mixed = true;
    CHECK(bad.closure(&mixed) == SurfaceClosure::kOpen);
    CHECK_FALSE(mixed);  // every triangle, not only the bad one
  }
  SECTION("an open box (one face missing) has a hole") {
    Soup s = cube();
    s.indices.resize(s.indices.size() - 6);
    CHECK(s.closure() == SurfaceClosure::kOpen);
  }
  SECTION("a double-faced sheet (both windings, same vertices) encloses nothing") {
    Soup s;
    s.positions.resize(4, 3);
    s.positions << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
    s.indices = {0, 1, 2, 0, 2, 3, 0, 2, 1, 0, 3, 2};
    CHECK(s.closure() == SurfaceClosure::kOpen);
  }
  SECTION("one face wound the wrong way") {
    Soup s = cube();
    flip(s, 4, 2);
    CHECK(s.closure() == SurfaceClosure::kOpen);
  }
  SECTION("a fin on a cube's edge stays two-sided, the cube does not") {
    Soup s = cube();
    s.positions.conservativeResize(9, 3);
    s.positions.row(8) << 0.5f, 2.0f, 0.5f;
    s.indices.insert(s.indices.end(), {2, 6, 8});  // on the edge (1,1,0)-(1,1,1)
    const std::vector<SurfaceClosure> c = triangle_closure(s.positions, s.indices);
    REQUIRE(c.size() == 13);
    for (size_t t = 0; t < 12; ++t) CHECK(c[t] == SurfaceClosure::kOutward);
    CHECK(c[12] == SurfaceClosure::kOpen);
  }
  SECTION("an open box next to a closed one: only the closed one culls") {
    Soup s = cube();
    add_cube(s, Eigen::Vector3f(3, 0, 0), false);
    s.indices.resize(s.indices.size() - 6);
    const std::vector<SurfaceClosure> c = triangle_closure(s.positions, s.indices);
    REQUIRE(c.size() == 22);
    for (size_t t = 0; t < c.size(); ++t) CHECK(c[t] == (t < 12 ? SurfaceClosure::kOutward : SurfaceClosure::kOpen));
  }
}

TEST_CASE("triangle_closure: closed solids cull the faces turned away", "[render]") {
  CHECK(cube().closure() == SurfaceClosure::kOutward);
  CHECK(cube(true).closure() == SurfaceClosure::kOutward);  // seams welded by position
  Soup inverted = cube(true);
  flip(inverted, 0, 12);
  CHECK(inverted.closure() == SurfaceClosure::kInward);
  Soup two = cube();
  add_cube(two, Eigen::Vector3f(3, 0, 0), true);
  CHECK(two.closure() == SurfaceClosure::kOutward);
  Soup degenerate = cube();
  degenerate.indices.insert(degenerate.indices.end(), {0, 0, 1});  // zero area: ignored, itself two-sided
  const std::vector<SurfaceClosure> d = triangle_closure(degenerate.positions, degenerate.indices);
  REQUIRE(d.size() == 13);
  CHECK(d[0] == SurfaceClosure::kOutward);
  CHECK(d[11] == SurfaceClosure::kOutward);
  CHECK(d[12] == SurfaceClosure::kOpen);
  // Two cubes touching along an edge (four triangles on it, as decimation can leave): both still closed.
  Soup pinched = cube();
  add_cube(pinched, Eigen::Vector3f(1, 1, 0), false);
  CHECK(pinched.closure() == SurfaceClosure::kOutward);
  // A cube split into two "materials" (separate vertices along the seam) is still one closed piece.
  Soup seam = cube(true);
  CHECK(seam.closure() == SurfaceClosure::kOutward);
  // Pieces wound opposite ways each keep their own orientation.
  Soup opposite = cube();
  add_cube(opposite, Eigen::Vector3f(3, 0, 0), true);
  flip(opposite, 12, 12);
  const std::vector<SurfaceClosure> c = triangle_closure(opposite.positions, opposite.indices);
  for (size_t t = 0; t < c.size(); ++t) CHECK(c[t] == (t < 12 ? SurfaceClosure::kOutward : SurfaceClosure::kInward));
}

TEST_CASE("culling closed parts changes no pixel that matters on any corpus model", "[render][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  test::gl_context();
  const char* models[] = {"KhronosFox/Fox.glb",           "QuaterniusHorse/Horse.glb",
                          "QuaterniusWolf/Wolf.glb",      "QuaterniusDragon/Dragon.glb",
                          "QuaterniusSnake/Snake.glb",    "QuaterniusApatosaurus/Apatosaurus.glb",
                          "RobotExpressive/RobotExpressive.glb", "RiggedFigure/RiggedFigure.glb",
                          "RiggedSimple/RiggedSimple.glb"};
  std::vector<std::string> paths;
  for (const char* m : models) paths.push_back((test::corpus_dir() / m).string());
  paths.push_back((test::source_dir() / "assets/dragon.glb").string());
  const int w = 400, h = 300;
  auto target = RenderTarget::create(w, h);
  REQUIRE(target.ok());
  for (const std::string& path : paths) {
    auto rig = io::import_gltf(path);
    INFO(path << ": " << rig.error());
    REQUIRE(rig.ok());
    auto scene = CharacterScene::create(*rig);
    REQUIRE(scene.ok());
    SceneRenderer renderer;
    (*scene)->add_to(renderer);
    (*scene)->skeleton_pass().enabled = false;  // the mesh alone
    SkinnedMeshRenderer& mesh = (*scene)->mesh_pass().mesh;
    std::vector<Pose> poses{bind_pose(rig->skeleton)};
    for (const Clip& clip : rig->clips) poses.push_back(sample_clip(rig->skeleton, clip, 0.5 * clip.duration));
    int worst = 0, frames = 0;
    for (const Pose& pose : poses) {
      REQUIRE((*scene)->set_pose(pose).ok());
      for (float yaw : {0.0f, 120.0f, 240.0f}) {
        OrbitCamera camera;
        (*scene)->frame_camera(camera, static_cast<float>(w) / h);
        camera.orbit(yaw, 25.0f);
        Image images[2];
        for (int cull = 0; cull < 2; ++cull) {
          mesh.cull_closed_parts = cull == 1;
          target->bind();
          renderer.render(camera, w, h, 1.0f, 0.0);
          images[cull] = target->read_pixels();
        }
        int differing = 0;  // pixels off by more than a rounding step in any channel
        for (size_t i = 0; i < images[0].rgba.size(); i += 4) {
          int d = 0;
          for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(images[0].rgba[i + c] - images[1].rgba[i + c]));
          differing += d > 2;
        }
        worst = std::max(worst, differing);
        ++frames;
      }
    }
    WARN(path << ": " << mesh.culled_triangle_count() << " of " << rig->mesh.indices.size() / 3
              << " triangles in closed parts; worst frame of " << frames << " differs in " << worst << " of "
              << w * h << " pixels");
    // Depth ties at silhouettes may flip a few pixels between a front face and the back face behind it.
    CHECK(worst <= w * h / 2000);
  }
}
