// project_json: the project file, a small JSON next to the character ("Dragon.tangible.json") so a user can
// come back tomorrow. Format (version 1):
//   { "format": "tangible-project", "version": 1,
//     "character": "Dragon.glb",            // relative to the project file's folder (or absolute)
//     "kit": { ...kit JSON (docs/kit-format.md)... }, "kit_source": "default.json",
//     "plan": "Dragon.plan.json",           // relative; "" when not reduced yet
//     "sample_clips": ["Flying", "Attack"], // clips whose keyframes count as sample poses
//     "reduction_seconds": 12.5,            // wall time of the reduction that made the plan (0 = unknown)
//     "curve": [{"joints": 0, "error": 3.1, "ratio": 1, "position_ratio": 1, "greedy_ratio": 1}, ...],
//                                           // the error-vs-joints curve computed with the plan ([] = none)
//     "morph_mapping": {                    // blend shapes driven by joints or sliders (issue 18); absent =
//     none
//       "sources": [{"kind": "slider", "index": 0}],   // morph_source_kind_name: free joint, plan joint,
//                                                      // slider, pose joint; index >= 0 (meaning per kind)
//       "rows": [{"source": 0, "angle": "bend a",      // morph_angle_name; source indexes "sources"
//                 "channel": 2, "target": "smile",     // morph channel of the character; "target" is its
//                                                      // name, written for the reader and not read back
//                 "angle_zero": 0.0, "angle_one": 0.785398}]},  // radians (weight 0 / weight 1)
//     "sample_pose_source": {"kind": "file", "path": "dancer.glb"},
//                                           // where the sample poses come from (issue 26): "clips" (the
//                                           // file's own), "library" (the built-in humanoid poses) or "file"
//                                           // (another glTF's clips; "path" relative like "character");
//                                           // absent = the default (the clips, or the library for a
//                                           // humanoid without clips)
//     "calibration": null,                  // the device calibration (io/calibration_json.h), null = none;
//                                           // checked on reading, typed access: io/project_calibration.h
//     "takes": [],                          // filled in by the live-mode features; kept verbatim
//     "hand_poses": [                       // sample poses posed by hand in the Pose tab (issue 26); absent
//     = none
//       {"rotations": [[w, x, y, z], ...],  // #J local rotations (unit quaternions), joint order
//        "translations": [[x, y, z], ...]}] // #J local translations, the character's units
//   }
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/device/kit.h"
#include "core/device/morph_mapping.h"
#include "core/reduction/reduction.h"

namespace tangible::io {

inline constexpr int kProjectFormatVersion = 1;

struct Project {
  std::string character;                  // as stored (relative to the project folder, or absolute)
  std::optional<Kit> kit;
  std::string kit_source;                 // shipped kit file name the kit came from, "" when edited
  std::string plan;                       // plan file, as stored; "" = none
  std::vector<std::string> sample_clips;  // clip names; empty = all clips
  double reduction_seconds = 0.0;         // wall time of the reduction (and curve) that made the plan
  std::vector<CurvePoint> curve;          // error-vs-joints curve that came with the plan; empty = none
  // Blend-shape mapping (core/device/morph_mapping.h). The parser checks its form (kinds, angle names,
  // indices >= 0, sources named by rows exist, finite angles); check_morph_mapping against the character's
  // channel count is the opener's job, which knows the character.
  MorphMapping morph_mapping;
  std::vector<std::string> morph_channel_names;  // written as the rows' "target" (may be empty); not read
  // Where the sample poses come from: "" (not stored: the default), "clips", "library" or "file"; for
  // "file", sample_pose_path is the glTF as stored (relative to the project folder, or absolute).
  std::string sample_pose_kind;
  std::string sample_pose_path;
  std::string calibration_json = "null";  // calibration JSON ("null" = none); io/project_calibration.h
  std::string takes_json = "[]";
  // Sample poses made by hand (Pose tab, "Add as sample pose"). The parser checks their form (same count of
  // rotations and translations, finite, non-zero quaternions); the joint count is the opener's to check.
  struct HandPose {
    std::vector<Eigen::Quaterniond> rotations;  // #J, unit
    std::vector<Eigen::Vector3d> translations;  // #J
  };
  std::vector<HandPose> hand_poses;
};

// "folder/Dragon.glb" -> "folder/Dragon.tangible.json".
std::string project_path_for(const std::string& character_path);
// Paths stored in `project` resolved against the project file's folder.
std::string resolve_project_path(const std::string& project_path, const std::string& stored);

Result<Project> read_project(const std::string& path);
Result<Project> parse_project(const std::string& text, const std::string& where);
Status write_project(const Project& project, const std::string& path);
std::string project_to_json_text(const Project& project);

}  // namespace tangible::io
