// read_vrm_expressions: a VRM avatar's expressions as morph channels (issue 26): VRM 1.0
// extensions.VRMC_vrm.expressions.{preset,custom}.NAME.morphTargetBinds [{node, index, weight 0..1}] and
// VRM 0.x extensions.VRM.blendShapeMaster.blendShapeGroups [{name, presetName, binds [{mesh, index,
// weight 0..100}]}]. Material colour and texture binds are not read (Tangible drives blend shapes only).
// name_vrm_expression_targets then names each blend shape that is the whole of one expression after it,
// so that the joint-to-weights mapping (core/device/morph_mapping.h) lists "aa", "happy", "blink", ...
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/rig/morph_targets.h"

namespace tangible::io {

struct VrmExpression {
  std::string name;  // VRM 1.0's preset or custom name; VRM 0.x: presetName ("a", "joy", ...) unless
                     // "unknown", else the group's name
  bool preset = false;
  // (morph channel over all groups (morph_targets.h), weight in [0, 1]) of each bind to a blend shape the
  // rig has; binds to meshes without blend shapes in the rig are dropped.
  std::vector<std::pair<int, float>> channels;
};

// Inputs:  gltf      the file's JSON; groups: the rig's morph groups (gltf_node: the node of each)
// Output:  the expressions in file order (empty without a VRM extension or without expressions). Errors
//          (wrong JSON types, a bind to a target index the mesh does not have) read
//          "<file>: extensions.VRMC_vrm.expressions.preset.aa.morphTargetBinds[0]: target 9 of node 4 ...".
Result<std::vector<VrmExpression>> read_vrm_expressions(const nlohmann::json& gltf,
                                                        const std::vector<MorphGroup>& groups,
                                                        const std::string& filename);

// Renames each target that is the only bind of an expression (at full weight) "<expression> (<target
// name>)"; returns how many were renamed.
int name_vrm_expression_targets(const std::vector<VrmExpression>& expressions,
                                std::vector<MorphGroup>& groups);

}  // namespace tangible::io
