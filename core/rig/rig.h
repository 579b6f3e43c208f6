// Rig: a loaded character, as plain data: skeleton, skinned mesh, clips, sample poses and what the
// importer noticed. Made by io/ (glTF import) or by the demo generator; read by everything else.
#pragma once

#include <string>
#include <vector>

#include "core/rig/clip.h"
#include "core/rig/humanoid_map.h"
#include "core/rig/pose.h"
#include "core/rig/skeleton.h"
#include "core/rig/skinned_mesh.h"

namespace tangible {

// What the importer found odd and fixed or reported; shown by `tangible info`.
struct ImportReport {
  int renormalised_weights = 0;        // vertices whose weights did not sum to 1
  int dropped_duplicate_poses = 0;     // sample poses within the duplicate threshold of an earlier one
  int rigid_mesh_vertices = 0;         // vertices of meshes parented to a joint
  int computed_normals = 0;            // vertices whose normals were computed
  double bind_vs_default_max_angle = 0;  // radians: largest local rotation difference bind vs default
  int bind_vs_default_joints = 0;      // joints whose default node pose differs from the bind pose
  // The file has morph targets and no skin ("morph mode"): the skeleton is the nodes that carry the morphed
  // meshes and their ancestors, one joint per node, each mesh rigidly on its node's joint; only blend
  // shapes (and those nodes' own animation) are there to drive.
  bool morph_only = false;
  std::vector<std::string> notes;      // one line each, user-facing
  // Things that could not be read and were left out without failing the load (e.g. a texture whose image
  // is missing or corrupt: the part shows its base colour factor). One line each, user-facing, naming the
  // file and the glTF element; shown highlighted on the Inspect tab.
  std::vector<std::string> warnings;
};

struct Rig {
  std::string source_path;  // the file it came from ("" when generated)
  Skeleton skeleton;
  SkinnedMesh mesh;
  std::vector<Clip> clips;
  std::vector<SamplePose> samples;  // keyframes of all clips, near-duplicates removed
  HumanoidMap humanoid;             // which joint is which human bone (source kNone: not a humanoid)
  ImportReport report;
};

}  // namespace tangible
