// instruction_step_views: the camera of an assembly step's picture, chosen so that the new part is seen
// (not hidden behind the parts already built) and every part of the step is inside the picture.
//
// Framing is exact, from the boxes around each part's pieces (DeviceRenderer::part_corners): the camera's
// distance is the smallest at which every corner lies inside the frustum, less a margin. The direction is
// chosen among candidates around the step (8 turns x 3 tilts): for each, an id picture of the step
// (DeviceRenderer::draw_ids) counts the new part's visible pixels against its pixels drawn alone; the best
// visible fraction wins, then the outlet it plugs into (the marker's visible share), with small preferences
// for looking across the new part's inlet (not into the dark
// cap it plugs in by) and for staying near the preferred direction (the previous step's), so pages follow one
// another. Needs a current GL 3.3 core context; the caller's framebuffer binding and viewport are restored.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "core/common/result.h"
#include "core/device/assembly_steps.h"
#include "core/device/device_layout.h"
#include "render/device_renderer.h"
#include "render/orbit_camera.h"

namespace tangible::render {

// A camera from (yaw, pitch) radians framing every part `view` shows, for a picture of `aspect` (width /
// height). `margin` (0..1]: the parts fill at most this fraction of the half-width and half-height from the
// centre; `top_free` (0..0.5): a band of that fraction of the height kept free at the top (for a caption).
OrbitCamera frame_step(const DeviceRenderer& renderer, const DeviceView& view, float yaw, float pitch,
                       float aspect, float margin = 0.9f, float top_free = 0.0f);

// What an id picture of `view` from `camera` (width x height pixels) shows of part `part` (index into the
// plan's parts).
struct StepVisibility {
  int pixels_alone = 0;    // the part's pixels drawn alone
  int pixels_visible = 0;  // its pixels with every other part of the view (and the outlet marker) drawn
  double fraction = 0.0;   // visible / alone (0 when the part is not in the picture at all)
  bool all_inside = true;  // no pixel of any part of the view on the picture's border rows or columns
  // The outlet marker (where the new part plugs in): its visible share (1 when the view marks none).
  double marker_fraction = 1.0;
  std::vector<int> parts_on_border;  // parts (indices) that touch the border
};
Result<StepVisibility> measure_step_view(DeviceRenderer& renderer, const DeviceView& view, int part,
                                         const OrbitCamera& camera, int width, int height);

// The share of a booklet picture's height its caption takes at the top (title and two lines of text).
inline constexpr float kCaptionBand = 0.15f;

struct StepViewChoice {
  OrbitCamera camera;
  float yaw = 0.0f, pitch = 0.0f;
  double fraction = 0.0;  // the new part's visible fraction from there (id picture of the choice)
};

// The camera for the picture of a step: `view` (step_view of the step), `part` its new part. `aspect` of the
// picture; `margin` and `top_free` as frame_step. Candidates start at (preferred_yaw, preferred_pitch).
Result<StepViewChoice> choose_step_view(DeviceRenderer& renderer, const DeviceView& view, int part, float aspect,
                                        float preferred_yaw, float preferred_pitch, float margin = 0.9f,
                                        float top_free = 0.0f);

// The booklet's step pictures: for every step of `steps`, its view (step_view, `model`: device mm -> world)
// and the camera choose_step_view gives it for a picture of `aspect`, each step preferring the turn of the one
// before (the first: yaw) and the tilt `pitch`. The caption band at the top (`top_free` of the height) stays free.
struct BookletStepView {
  DeviceView view;
  StepViewChoice choice;
};
Result<std::vector<BookletStepView>> booklet_step_views(DeviceRenderer& renderer, const AssemblyInstructions& steps,
                                                        const DeviceLayout& layout, const glm::mat4& model,
                                                        float aspect, float yaw, float pitch,
                                                        float top_free = kCaptionBand);

}  // namespace tangible::render
