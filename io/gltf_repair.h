// repair_gltf_for_export: an export of a character's own file writes what Tangible's importer corrected,
// so that the output passes the Khronos glTF-Validator even when the source does not. On the content
// passed through (gltf_builder_from_document), in place:
//   - skin weights, read as the importer reads them (io/gltf_skin_weights.cpp): negative weights count as
//     0, every vertex's weights over all WEIGHTS_n sets are scaled to sum 1 (exactly, as the validator
//     sums float32), a vertex with no usable weight (all NaN, zero or negative) gets the row the importer
//     gave it (read_skin_weight_rows: its nearest weighted neighbour's, or weight 1 on the joint at or above
//     the mesh node; weight 1 on the skin's first joint when no node skins the mesh). Only primitives with
//     a vertex the validator would refuse are rewritten, into new float (and, where joints change,
//     integer) accessors; a replaced weights accessor nothing else uses becomes a copy of its replacement
//     (the validator refuses NaN even in unused accessors);
//   - a skin.skeleton that is not a common root of the skin's joints (SKIN_SKELETON_INVALID): replaced by
//     the joints' lowest common root, or removed when they have none (the importer does not use it);
//   - node rotations that are not unit quaternions: normalised (the importer normalises them).
// Returns one user-facing line per repair, e.g. "meshes/0/primitives/1: skin weights of 210 vertices
// renormalised"; empty when nothing needed it. Errors name the file and the accessor.
#pragma once

#include <string>
#include <vector>

#include "core/common/result.h"
#include "io/gltf_builder.h"
#include "io/gltf_document.h"

namespace tangible::io {

// `source` is the loaded file, `out` its pass-through (same JSON indices).
Result<std::vector<std::string>> repair_gltf_for_export(const GltfDocument& source, GltfBuilder& out);

}  // namespace tangible::io
