// check_gltf_schema: the JSON types and index ranges of core glTF 2.0, checked before tinygltf sees the
// document, so that a malformed file gives one clear message instead of a misparse (tinygltf 2.7 is lax:
// it skips wrongly typed properties or reads -1 as an index).
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "core/common/result.h"

namespace tangible::io {

// Input: the parsed top-level JSON object of a glTF 2.0 document.
// Returns an error naming the JSON element, e.g. "materials/0/pbrMetallicRoughness: expected an object,
// got array" (the caller prefixes the file name). Empty top-level arrays are accepted (harmless).
Status check_gltf_schema(const nlohmann::json& doc);

}  // namespace tangible::io
