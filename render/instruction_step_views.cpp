#include "render/instruction_step_views.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "render/instruction_views.h"
#include "render/render_target.h"
#include "render/scene_renderer.h"

namespace tangible::render {
namespace {

struct Axes {
  glm::vec3 right, up, back;  // camera frame of (yaw, pitch); back points towards the camera
};

Axes axes_of(float yaw, float pitch) {
  OrbitCamera c;
  c.yaw = yaw;
  c.pitch = pitch;
  c.distance = 1.0f;
  c.target = glm::vec3(0.0f);
  const glm::mat4 v = c.view();
  return {glm::vec3(v[0][0], v[1][0], v[2][0]), glm::vec3(v[0][1], v[1][1], v[2][1]), glm::normalize(c.eye())};
}

// The interval of camera offsets e along one screen axis for which every point (offset p, depth d = ez - pz
// in front of the camera) satisfies -lo * t * d <= p - e <= hi * t * d; empty when first > second.
std::pair<float, float> feasible(const std::vector<glm::vec3>& pts, int axis, float ez, float t, float lo, float hi) {
  float from = -1e30f, to = 1e30f;
  for (const glm::vec3& p : pts) {
    const float d = ez - p.z;
    if (d <= 0.0f) return {1.0f, -1.0f};
    from = std::max(from, p[axis] - hi * t * d);
    to = std::min(to, p[axis] + lo * t * d);
  }
  return {from, to};
}

// RAII: the caller's framebuffer, viewport, scissor and clear colour.
struct SavedGl {
  GLint fbo = 0, viewport[4] = {0, 0, 1, 1};
  GLboolean scissor = GL_FALSE;
  GLfloat clear[4] = {0, 0, 0, 0};
  SavedGl() {
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &fbo);
    glGetIntegerv(GL_VIEWPORT, viewport);
    scissor = glIsEnabled(GL_SCISSOR_TEST);
    glGetFloatv(GL_COLOR_CLEAR_VALUE, clear);
  }
  ~SavedGl() {
    glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(fbo));
    glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
    if (scissor) glEnable(GL_SCISSOR_TEST);
    glClearColor(clear[0], clear[1], clear[2], clear[3]);
  }
};

int pixel_id(const Image& im, int i) { return im.rgba[4 * i] | (im.rgba[4 * i + 1] << 8); }

}  // namespace

OrbitCamera frame_step(const DeviceRenderer& renderer, const DeviceView& view, float yaw, float pitch,
                       float aspect, float margin, float top_free) {
  std::vector<glm::vec3> world;
  for (int i = 0; i < static_cast<int>(renderer.plan().parts.size()); ++i) renderer.part_corners(view, i, world);
  OrbitCamera cam;
  cam.yaw = yaw;
  cam.pitch = pitch;
  if (world.empty()) {
    cam.frame(glm::vec3(-0.05f), glm::vec3(0.05f), aspect);
    return cam;
  }
  glm::vec3 lo = world[0], hi = world[0];
  for (const glm::vec3& w : world) lo = glm::min(lo, w), hi = glm::max(hi, w);
  const glm::vec3 centre = 0.5f * (lo + hi);
  const float radius = std::max(0.5f * glm::length(hi - lo), 1e-4f);
  const Axes a = axes_of(yaw, pitch);
  std::vector<glm::vec3> pts;  // (right, up, back) offsets from the centre
  pts.reserve(world.size());
  for (const glm::vec3& w : world) {
    const glm::vec3 d = w - centre;
    pts.emplace_back(glm::dot(d, a.right), glm::dot(d, a.up), glm::dot(d, a.back));
  }
  const float ty = std::tan(0.5f * cam.fov_y), tx = ty * std::max(aspect, 0.1f);
  const float m = std::clamp(margin, 0.05f, 1.0f);
  const float top = std::max(m - 2.0f * std::clamp(top_free, 0.0f, 0.45f), 0.05f);
  auto ok = [&](float ez) {
    const auto x = feasible(pts, 0, ez, tx, m, m);
    const auto y = feasible(pts, 1, ez, ty, m, top);
    return x.first <= x.second && y.first <= y.second;
  };
  // The smallest distance at which a camera offset fits every corner: bisection (feasibility grows with ez).
  float far = 2.0f * radius;
  while (!ok(far)) far *= 2.0f;
  float near = 0.0f;
  for (int k = 0; k < 48; ++k) {
    const float mid = 0.5f * (near + far);
    (ok(mid) ? far : near) = mid;
  }
  const auto x = feasible(pts, 0, far, tx, m, m);
  const auto y = feasible(pts, 1, far, ty, m, top);
  cam.target = centre + a.right * (0.5f * (x.first + x.second)) + a.up * (0.5f * (y.first + y.second));
  cam.distance = far;
  cam.near_plane = std::max(far - 2.0f * radius, far * 0.01f) * 0.5f;
  cam.far_plane = far + 40.0f * radius;
  return cam;
}

Result<StepVisibility> measure_step_view(DeviceRenderer& renderer, const DeviceView& view, int part,
                                         const OrbitCamera& camera, int width, int height) {
  if (width < 3 || height < 3) return Error{"measure_step_view: picture smaller than 3 x 3 pixels"};
  if (part < 0 || part >= static_cast<int>(renderer.plan().parts.size()))
    return Error{"measure_step_view: part " + std::to_string(part) + " is not in the plan"};
  SavedGl saved;
  auto target = RenderTarget::create(width, height, 1);
  if (!target) return Error{target.error()};
  target->bind();
  glDisable(GL_SCISSOR_TEST);
  glClearColor(0, 0, 0, 0);
  const FrameContext frame = SceneRenderer::make_frame(camera, width, height, 1.0f, 0.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  renderer.draw_ids(frame, view);
  const Image all = target->read_pixels();
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  renderer.draw_ids(frame, view, part);
  const Image alone = target->read_pixels();
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  renderer.draw_ids(frame, view, DeviceRenderer::kMarkerOnly);
  const Image marker = target->read_pixels();
  if (Status s = check_gl("step view id picture"); !s) return Error{s.error()};
  StepVisibility v;
  const int id = part + 1;
  for (int i = 0; i < width * height; ++i) {
    v.pixels_alone += pixel_id(alone, i) == id;
    v.pixels_visible += pixel_id(all, i) == id;
  }
  v.fraction = v.pixels_alone > 0 ? static_cast<double>(v.pixels_visible) / v.pixels_alone : 0.0;
  int marker_alone = 0, marker_visible = 0;
  for (int i = 0; i < width * height; ++i) {
    marker_alone += pixel_id(marker, i) == DeviceRenderer::kMarkerId;
    marker_visible += pixel_id(all, i) == DeviceRenderer::kMarkerId;
  }
  v.marker_fraction = marker_alone > 0 ? static_cast<double>(marker_visible) / marker_alone : 1.0;
  std::vector<bool> on_border(renderer.plan().parts.size(), false);
  auto border = [&](const Image& im, int x, int y) {
    const int p = pixel_id(im, y * width + x) - 1;
    if (p >= 0 && p < static_cast<int>(on_border.size())) on_border[p] = true;
  };
  for (int x = 0; x < width; ++x) border(all, x, 0), border(all, x, height - 1), border(alone, x, 0), border(alone, x, height - 1);
  for (int y = 0; y < height; ++y) border(all, 0, y), border(all, width - 1, y), border(alone, 0, y), border(alone, width - 1, y);
  for (size_t p = 0; p < on_border.size(); ++p)
    if (on_border[p]) v.parts_on_border.push_back(static_cast<int>(p));
  v.all_inside = v.parts_on_border.empty();
  return v;
}

Result<StepViewChoice> choose_step_view(DeviceRenderer& renderer, const DeviceView& view, int part, float aspect,
                                        float preferred_yaw, float preferred_pitch, float margin, float top_free) {
  const float pi = std::numbers::pi_v<float>;
  const int w = 160, h = std::clamp(static_cast<int>(std::lround(160.0f / std::max(aspect, 0.1f))), 40, 320);
  // The new part's inlet axis in the world (+x of its inlet frame points into the part).
  glm::vec3 inlet(0.0f);
  if (view.layout && part >= 0 && part < static_cast<int>(view.layout->parts.size())) {
    const Eigen::Vector3d x = view.layout->parts[part].inlet.linear() * Eigen::Vector3d::UnitX();
    inlet = glm::vec3(view.model * glm::vec4(x.x(), x.y(), x.z(), 0.0f));
    if (glm::length(inlet) > 0.0f) inlet = glm::normalize(inlet);
  }
  const float pitches[3] = {std::clamp(preferred_pitch, -1.2f, 1.2f), std::clamp(preferred_pitch + 0.55f, -1.2f, 1.2f),
                            std::clamp(preferred_pitch - 0.45f, -1.2f, 1.2f)};
  StepViewChoice best;
  double best_score = -1e30;
  for (int k = 0; k < 8; ++k) {
    const float yaw = preferred_yaw + (k < 5 ? k : k - 8) * (pi / 4.0f);
    for (int j = 0; j < 3; ++j) {
      const float pitch = pitches[j];
      const OrbitCamera cam = frame_step(renderer, view, yaw, pitch, aspect, margin, top_free);
      auto seen = measure_step_view(renderer, view, part, cam, w, h);
      if (!seen) return Error{seen.error()};
      const glm::vec3 to_eye = glm::normalize(cam.eye() - cam.target);
      const float into_cap = std::max(0.0f, -glm::dot(to_eye, inlet));
      const float near_preferred = 0.5f * (1.0f + std::cos(yaw - preferred_yaw)) *
                                   (1.0f - std::min(std::abs(pitch - preferred_pitch) / 1.5f, 1.0f));
      const double score = std::min(seen->fraction, 0.9) + 0.1 * seen->fraction +
                           0.35 * std::min(seen->marker_fraction, 0.75) - 0.3 * into_cap * into_cap +
                           0.12 * near_preferred;
      if (score > best_score) {
        best_score = score;
        best.camera = cam;
        best.yaw = std::remainder(yaw, 2.0f * pi);
        best.pitch = pitch;
        best.fraction = seen->fraction;
      }
    }
  }
  return best;
}

Result<std::vector<BookletStepView>> booklet_step_views(DeviceRenderer& renderer, const AssemblyInstructions& steps,
                                                        const DeviceLayout& layout, const glm::mat4& model,
                                                        float aspect, float yaw, float pitch, float top_free) {
  std::vector<BookletStepView> out;
  const Plan& plan = renderer.plan();
  for (int i = 0; i < static_cast<int>(steps.steps.size()); ++i) {
    BookletStepView v;
    v.view = step_view(plan, steps, i, layout, model);
    auto choice = choose_step_view(renderer, v.view, steps.steps[i].part, aspect, yaw, pitch, 0.9f, top_free);
    if (!choice) return Error{choice.error()};
    v.choice = *choice;
    yaw = choice->yaw;  // the next page turns from here; its tilt is chosen around the first one again
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace tangible::render
