// kit_json: reads and writes kit files (docs/kit-format.md): the joints and splitter types a user has.
// Errors name the file and the field, e.g. "kit.json: splitters[1].outlets[2].direction: expected 3 numbers".
#pragma once

#include <string>


#include "core/device/kit.h"
#include "core/common/result.h"

namespace tangible::io {

inline constexpr int kKitFormatVersion = 1;

Result<Kit> read_kit(const std::string& path);
// Parses kit JSON text; `where` names the source in messages.
Result<Kit> parse_kit(const std::string& text, const std::string& where);
Status write_kit(const Kit& kit, const std::string& path);
std::string kit_to_json_text(const Kit& kit);

}  // namespace tangible::io
