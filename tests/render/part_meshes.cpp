#include "render/part_meshes.h"

#include <cmath>

#include "plan_fixtures.h"
#include "render/device_renderer.h"
#include "render/image_io.h"
#include "render/instruction_views.h"
#include "render/offscreen_context.h"
#include "test_support.h"

using namespace tangible;
using namespace tangible::render;

namespace {

void check_well_formed(const PartMesh& m) {
  REQUIRE(m.vertex_count() > 0);
  CHECK(m.normals.size() == m.positions.size());
  CHECK(m.tones.size() == m.positions.size());
  CHECK(m.indices.size() % 3 == 0);
  for (uint32_t i : m.indices) REQUIRE(i < static_cast<uint32_t>(m.vertex_count()));
  for (const Eigen::Vector3f& n : m.normals) REQUIRE(std::abs(n.norm() - 1.0f) < 1e-4f);
}

int count_tone(const PartMesh& m, PartTone tone) {
  int n = 0;
  for (PartTone t : m.tones) n += t == tone;
  return n;
}

}  // namespace

TEST_CASE("digit_mesh: out-of-range digits are empty, segment counts match", "[part_meshes]") {
  CHECK(digit_mesh(-1, 7, 1, PartTone::kLabel).vertex_count() == 0);
  CHECK(digit_mesh(10, 7, 1, PartTone::kLabel).vertex_count() == 0);
  const int per_box = box_mesh({0, 0, 0}, {1, 1, 1}, PartTone::kBody).vertex_count();
  CHECK(digit_mesh(1, 7, 1, PartTone::kLabel).vertex_count() == 2 * per_box);
  CHECK(digit_mesh(8, 7, 1, PartTone::kLabel).vertex_count() == 7 * per_box);
  CHECK(digit_mesh(2, 7, 1, PartTone::kLabel).vertex_count() == 5 * per_box);
  const Eigen::AlignedBox3f b = digit_mesh(8, 7, 1, PartTone::kLabel).bounds();
  CHECK(b.sizes().y() == Approx(7 + 2 * 0.09 * 7).epsilon(1e-4));
  CHECK(b.min().z() == Approx(0.0f));
}

TEST_CASE("joint meshes are to scale: inlet at 0, pivot at 34.6 mm, outlet 31.6 mm past it", "[part_meshes]") {
  const JointMeshes j = joint_meshes();
  check_well_formed(j.inlet_half);
  check_well_formed(j.cross);
  check_well_formed(j.outlet_half);
  CHECK(j.inlet_half.bounds().min().x() == Approx(0.0f).margin(1e-5));
  CHECK(j.outlet_half.bounds().max().x() == Approx(31.6f));
  // The inlet half's fork surrounds the pivot; the cross is centred on it.
  CHECK(j.inlet_half.bounds().max().x() > 34.6f);
  CHECK(j.cross.bounds().center().norm() < 1e-4f);
  CHECK(count_tone(j.inlet_half, PartTone::kInlet) > 0);
  CHECK(count_tone(j.outlet_half, PartTone::kOutlet) > 0);
  // Twist rings carry a white index mark each.
  CHECK(count_tone(j.inlet_half, PartTone::kLabel) > 0);
  CHECK(count_tone(j.outlet_half, PartTone::kLabel) > 0);
}

TEST_CASE("splitter meshes reach every outlet and number it", "[part_meshes]") {
  const Kit kit = test::default_test_kit();
  const PartDimensions dims;
  for (const SplitterType& type : kit.splitters) {
    INFO(type.name);
    const PartMesh m = splitter_mesh(type, dims);
    check_well_formed(m);
    CHECK(m.bounds().min().x() == Approx(0.0f).margin(1e-5));
    const Eigen::Vector3f hub(19.0f, 0, 0);
    for (const Eigen::Vector3d& d : type.outlet_directions) {
      float reach = 0;
      for (const Eigen::Vector3f& p : m.positions) reach = std::max(reach, (p - hub).dot(d.cast<float>()));
      CHECK(reach == Approx(21.5f).epsilon(1e-3));
    }
    // One numeral per outlet: digits 1..N have these many label boxes in total (1:2, 2:5, 3:5, 4:4, 5:5).
    const int boxes[] = {0, 2, 5, 5, 4, 5};
    int expected = 0;
    for (size_t k = 1; k <= type.outlet_directions.size(); ++k) expected += boxes[k];
    CHECK(count_tone(m, PartTone::kLabel) == expected * 24);
  }
}

TEST_CASE("a step picture shows the highlighted part and the faded device", "[part_meshes][gl]") {
  auto context = OffscreenContext::create();
  if (!context) {
    TANGIBLE_SKIP("no EGL context: " << context.error());
  }
  const Plan plan = test::branching_test_plan();
  auto steps = assembly_steps(plan);
  REQUIRE(steps.ok());
  auto layout = device_layout(plan);
  REQUIRE(layout.ok());
  auto renderer = DeviceRenderer::create(plan);
  REQUIRE(renderer.ok());
  std::shared_ptr<DeviceRenderer> shared = std::move(*renderer);
  SceneRenderer scene;
  auto pass = std::make_shared<DevicePass>(shared);
  scene.add_pass(pass);
  const glm::mat4 model = glm::mat4(0.001f);  // mm -> m (w stays 1 below)
  glm::mat4 m = model;
  m[3][3] = 1.0f;
  const int step = 5;  // J5 into outlet 2 of S2
  pass->view = step_view(plan, *steps, step, *layout, m);
  CHECK(pass->view.marked_part == 6);
  CHECK(pass->view.marked_outlet == 1);
  const OrbitCamera cam = camera_for(view_bounds(pass->view, plan));
  auto image = render_instruction_image(scene, cam, 480, 360, {"Step 6 of 8", steps->steps[step].text});
  REQUIRE(image.ok());
  const ImageStats stats = image_stats(*image);
  CHECK(stats.non_background > 0.05);
  CHECK(stats.distinct_colors > 200);
  // The highlighted part's own colour appears (lit, so within a tolerance).
  const glm::vec3 c = shared->part_color(steps->steps[step].part) * 255.0f;
  int near = 0;
  for (size_t i = 0; i < image->rgba.size(); i += 4) {
    const float d = std::abs(image->rgba[i] - c.r) + std::abs(image->rgba[i + 1] - c.g) +
                    std::abs(image->rgba[i + 2] - c.b);
    near += d < 60.0f;
  }
  CHECK(near > 200);
  const auto dir = test::scratch_dir("part_meshes");
  CHECK(write_png((dir / "step.png").string(), *image).ok());
}
