// plan_json: the device plan file (docs/plan-format.md, schema versioned). write_plan fills in the rig's
// sha256 when the plan has none. parse_plan checks the version and the type of every field, then the
// plan's rules (validate_plan, core/device/plan.h), then that the redundant fields agree with what they
// repeat (a part's node and name with its joint, a sample's rotations with skeleton.joints); every error
// names the field. read_plan also compares rig.sha256 with the rig file: a mismatch is a warning
// (Plan::warnings), since the character may have been re-exported.
#pragma once

#include <string>

#include "core/common/result.h"
#include "core/device/plan.h"
#include "core/rig/rig.h"

namespace tangible::io {

inline constexpr int kPlanFormatVersion = 1;

// rig: the rig the plan was made for (node indices and names of the joints, the file to hash).
Status write_plan(const Plan& plan, const Rig& rig, const std::string& path);
std::string plan_to_json_text(const Plan& plan, const Rig& rig);

Result<Plan> read_plan(const std::string& path);
Result<Plan> parse_plan(const std::string& text, const std::string& where);

// Lower-case hex SHA-256 of a file ("" when it cannot be read).
std::string sha256_file(const std::string& path);
std::string sha256_hex(const std::string& bytes);

}  // namespace tangible::io
