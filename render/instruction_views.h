// instruction_views: the pictures of the assembly instructions, from a plan's layout and steps:
//   * a step view: parts of earlier steps faded, the new part highlighted and pulled out of the outlet it
//     plugs into (marked), later parts hidden;
//   * the overview: the whole device in its rest configuration beside the character, with a line from each
//     part to the bone it drives (or the joint a splitter branches at).
// The device frame is turned so the base part sits as the bone it drives (base_frame_for_rig), so the
// device stands like the character. Headless images go through render_instruction_image().
// Needs a current GL 3.3 core context.
#pragma once

#include <string>

#include "core/device/assembly_steps.h"
#include "core/device/device_layout.h"
#include "core/rig/rig.h"
#include "render/device_renderer.h"
#include "render/orbit_camera.h"
#include "render/render_target.h"

namespace tangible::render {

// Inlet frame of the base part in the character's world (rotation only): the bind world rotation of the
// parent of the bone the base joint drives, times `pre` (plan.h); identity without a rig or for a
// splitter base. The device is then drawn with +Y up like the character.
Eigen::Isometry3d base_frame_for_rig(const Plan& plan, const Rig* rig);

// Device view of step `step` (0-based) of `steps`. `explode_mm`: how far the new part floats out of its
// outlet. `model`: device mm -> world.
DeviceView step_view(const Plan& plan, const AssemblyInstructions& steps, int step, const DeviceLayout& layout,
                     const glm::mat4& model, float explode_mm = 30.0f);

// World box (min, max) of what `view` shows (parts not hidden, exploded offset included).
std::pair<glm::vec3, glm::vec3> view_bounds(const DeviceView& view, const Plan& plan);

// A camera looking at `bounds` from (yaw, pitch), close enough that the box fills ~80% of the frame.
OrbitCamera camera_for(const std::pair<glm::vec3, glm::vec3>& bounds, float yaw = 0.7f, float pitch = 0.4f);

// The model matrix that puts the device (mm) beside the character: scaled to ~70% of its height, standing
// on the same floor, to the character's +x side. `rig` world bounds from the bind pose.
glm::mat4 device_beside_character(const DeviceLayout& layout, const glm::vec3& char_min, const glm::vec3& char_max);

// Lines from each physical part (its centre, as placed by `model`) to the world bind position of the
// skeleton joint it sits on, in the part's colour. With `states` (#parts), hidden parts get no line.
std::vector<DeviceLink> bone_links(const DeviceRenderer& renderer, const DeviceLayout& layout,
                                   const glm::mat4& model, const Rig& rig,
                                   const std::vector<PartState>* states = nullptr);

struct ImageCaption {
  std::string title;     // large, top-left ("Step 3 of 9")
  std::string subtitle;  // smaller, below it
};

// Renders `passes` (already set up) into a fresh width x height multisampled target and reads it back,
// with `caption` drawn on top. Clear colour: a light paper tone.
Result<Image> render_instruction_image(SceneRenderer& scene, const OrbitCamera& camera, int width, int height,
                                       const ImageCaption& caption, int samples = 4);

}  // namespace tangible::render
