#include "render/instruction_views.h"

#include <algorithm>

#include "core/rig/forward_kinematics.h"
#include <glm/gtc/matrix_transform.hpp>

#include "render/color_batch.h"

namespace tangible::render {
namespace {

glm::vec3 to_glm(const Eigen::Vector3d& v) { return glm::vec3(v.x(), v.y(), v.z()); }

// Draws the caption in pixels over the frame.
class CaptionPass : public DrawPass {
 public:
  const char* name() const override { return "caption"; }
  void draw(const FrameContext& frame) override {
    batch.clear();
    const float s = std::max(1.0f, frame.height / 320.0f);
    float y = 10.0f * s / 1.5f;
    if (!caption.title.empty()) {
      text_pixels(batch, caption.title, 12.0f * s / 1.5f, y, 1.5f * s, glm::vec4(0.12f, 0.13f, 0.16f, 1.0f));
      y += 13.0f * s;
    }
    if (!caption.subtitle.empty())
      text_pixels(batch, caption.subtitle, 12.0f * s / 1.5f, y, 0.9f * s, glm::vec4(0.25f, 0.27f, 0.3f, 1.0f));
    glDisable(GL_DEPTH_TEST);
    batch.draw(glm::ortho(0.0f, static_cast<float>(frame.width), static_cast<float>(frame.height), 0.0f));
  }
  ColorBatch batch;
  ImageCaption caption;
};

}  // namespace

Eigen::Isometry3d base_frame_for_rig(const Plan& plan, const Rig* rig) {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  if (!rig || plan.parts.empty()) return base;
  const PlanPart& p = plan.parts[0];
  const Skeleton& sk = rig->skeleton;
  if (p.kind != PartKind::kJoint || p.joint < 0 || p.joint >= sk.joint_count()) return base;
  Matrix4dVector world;
  forward_kinematics(sk, bind_pose(sk), world);
  const int parent = sk.parents[p.joint];
  const Eigen::Matrix4d above = parent >= 0 ? world[parent] : sk.root_parent_world[p.joint];
  // Rotation part only (scale removed column by column).
  Eigen::Matrix3d r = above.topLeftCorner<3, 3>();
  for (int c = 0; c < 3; ++c)
    if (r.col(c).norm() > 1e-12) r.col(c).normalize();
  base.linear() = Eigen::Quaterniond(r).normalized().toRotationMatrix() * p.pre.normalized().toRotationMatrix();
  return base;
}

DeviceView step_view(const Plan& plan, const AssemblyInstructions& steps, int step, const DeviceLayout& layout,
                     const glm::mat4& model, float explode_mm) {
  DeviceView v;
  v.layout = &layout;
  v.model = model;
  v.states.assign(plan.parts.size(), PartState::kHidden);
  const int count = static_cast<int>(steps.steps.size());
  step = std::clamp(step, 0, std::max(count - 1, 0));
  for (int i = 0; i < count; ++i) {
    const AssemblyStep& s = steps.steps[i];
    v.states[s.part] = i < step ? PartState::kFaded : i == step ? PartState::kHighlighted : PartState::kHidden;
  }
  if (count == 0) return v;
  const AssemblyStep& s = steps.steps[step];
  if (s.parent_part >= 0) {
    v.marked_part = s.parent_part;
    v.marked_outlet = s.parent_outlet;
    const Eigen::Vector3d axis =
        layout.parts[s.parent_part].outlets[s.parent_outlet].linear() * Eigen::Vector3d::UnitX();
    v.highlight_offset = to_glm(axis) * explode_mm;
  }
  return v;
}

std::pair<glm::vec3, glm::vec3> view_bounds(const DeviceView& view, const Plan& plan) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  if (!view.layout) return {glm::vec3(-1), glm::vec3(1)};
  for (size_t i = 0; i < plan.parts.size(); ++i) {
    const PartState st = view.states.size() == plan.parts.size() ? view.states[i] : PartState::kShown;
    if (st == PartState::kHidden || plan.parts[i].phantom) continue;
    const glm::vec3 off = st == PartState::kHighlighted ? view.highlight_offset : glm::vec3(0.0f);
    const PartPlacement& p = view.layout->parts[i];
    std::vector<glm::vec3> pts = {to_glm(p.inlet.translation()), to_glm(p.centre)};
    for (const auto& o : p.outlets) pts.push_back(to_glm(o.translation()));
    // Parts are ~10 mm thick around their axis points; a printed joint's board bay reaches ~30 mm from its
    // axis (render/part_housings.h: the 54 x 38 mm board stands across it).
    const float r = plan.kit.printed_housings && plan.parts[i].kind == PartKind::kJoint ? 30.0f : 11.0f;
    for (const glm::vec3& q : pts) {
      for (float dx : {-r, r})
        for (float dy : {-r, r})
          for (float dz : {-r, r}) {
            const glm::vec3 w = glm::vec3(view.model * glm::vec4(q + off + glm::vec3(dx, dy, dz), 1.0f));
            lo = glm::min(lo, w);
            hi = glm::max(hi, w);
          }
    }
  }
  if (lo.x > hi.x) return {glm::vec3(-1), glm::vec3(1)};
  return {lo, hi};
}

OrbitCamera camera_for(const std::pair<glm::vec3, glm::vec3>& bounds, float yaw, float pitch) {
  OrbitCamera cam;
  cam.yaw = yaw;
  cam.pitch = pitch;
  cam.frame(bounds.first, bounds.second);
  cam.distance *= 0.72f;  // frame() fits the bounding sphere; boxes of parts are far from spheres
  return cam;
}

glm::mat4 device_beside_character(const DeviceLayout& layout, const glm::vec3& char_min, const glm::vec3& char_max) {
  const Eigen::Vector3d dmin = layout.bounds.min(), dmax = layout.bounds.max();
  const glm::vec3 dsize = to_glm(dmax - dmin) + glm::vec3(22.0f);
  const glm::vec3 csize = char_max - char_min;
  // As tall as ~70% of the character, or of half its length for low, long ones (snakes, dragons' tails).
  const float reference = std::max(csize.y, 0.5f * std::max(csize.x, csize.z));
  const float s = reference * 0.85f / std::max(dsize.x, std::max(dsize.y, dsize.z));
  const glm::vec3 dcentre = to_glm(0.5 * (dmin + dmax));
  const glm::vec3 place(char_max.x + 0.55f * s * dsize.x + 0.03f * csize.x, char_min.y + 0.5f * s * dsize.y,
                        0.5f * (char_min.z + char_max.z));
  return glm::translate(glm::mat4(1.0f), place) * glm::scale(glm::mat4(1.0f), glm::vec3(s)) *
         glm::translate(glm::mat4(1.0f), -dcentre);
}

std::vector<DeviceLink> bone_links(const DeviceRenderer& renderer, const DeviceLayout& layout,
                                   const glm::mat4& model, const Rig& rig,
                                   const std::vector<PartState>* states) {
  std::vector<DeviceLink> links;
  const Plan& plan = renderer.plan();
  Matrix4dVector world;
  forward_kinematics(rig.skeleton, bind_pose(rig.skeleton), world);
  for (size_t i = 0; i < plan.parts.size(); ++i) {
    const PlanPart& p = plan.parts[i];
    if (p.phantom || p.joint < 0 || p.joint >= rig.skeleton.joint_count()) continue;
    if (states && states->size() == plan.parts.size() && (*states)[i] == PartState::kHidden) continue;
    const glm::vec3 from = glm::vec3(model * glm::vec4(to_glm(layout.parts[i].centre), 1.0f));
    const Eigen::Vector3d to = world[p.joint].block<3, 1>(0, 3);
    links.push_back({from, to_glm(to), glm::vec4(renderer.part_color(static_cast<int>(i)), 0.8f)});
  }
  return links;
}

Result<Image> render_instruction_image(SceneRenderer& scene, const OrbitCamera& camera, int width, int height,
                                       const ImageCaption& caption, int samples) {
  auto target = RenderTarget::create(width, height, samples);
  if (!target) return Error{target.error()};
  auto batch = ColorBatch::create();
  if (!batch) return Error{batch.error()};
  auto pass = std::make_shared<CaptionPass>();
  pass->batch = std::move(*batch);
  pass->caption = caption;
  scene.add_pass(pass);
  target->bind();
  const glm::vec4 old_clear = scene.clear_color;
  scene.clear_color = glm::vec4(0.965f, 0.962f, 0.952f, 1.0f);
  scene.render(camera, width, height, 1.0f, 0.0);
  scene.clear_color = old_clear;
  scene.remove_pass("caption");
  Image image = target->read_pixels();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (Status s = check_gl("instruction image"); !s) return Error{s.error()};
  return image;
}

}  // namespace tangible::render
