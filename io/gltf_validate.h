// validate_gltf_contents: the validation stage of the importer, after the container and JSON checks and
// before any rig is built. Decodes every accessor that a mesh, skin or animation uses (bounds-checked,
// floats finite), checks that a primitive's attributes agree in count, that indices stay below the vertex
// count and that key times strictly increase. So a broken file is reported for what is broken (an index
// out of range) even when it would also fail later for another reason (no skin).
#pragma once

#include "core/common/result.h"
#include "io/gltf_document.h"

namespace tangible::io {

Status validate_gltf_contents(const GltfDocument& doc);

}  // namespace tangible::io
