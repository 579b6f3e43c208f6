// DeviceDescription: the physical device a plan prescribes, as the simulator builds it: joint and
// splitter parts (phantom splitters are not physical and vanish: their child plugs into the phantom's
// parent), each with a part id, its parent part and the port it plugs into.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/device/plan.h"
#include "core/common/result.h"

namespace tangible::hw {

struct DevicePart {
  uint32_t id = 0;  // non-zero part id, as kept in a real part's flash
  PartKind kind = PartKind::kJoint;
  int subtype = -1;     // splitters: index into Kit::splitters
  std::string label;    // the plan's label ("J3", "S1")
  int plan_index = -1;  // index into Plan::parts; -1: a free joint (add_free_joints)
  int parent = -1;      // index into DeviceDescription::parts; -1: plugged into the host
  int port = 0;         // outlet of the parent (0 below a joint)
  std::array<uint8_t, 3> colour{};
  std::vector<Eigen::Quaterniond> outlet_rotations;  // splitters: outlet_rotation(type, k) for each outlet
};

// The parts' UART transmit rings (firmware/board/*/board.c): the STM32F051 paper part's 512-byte ring
// holds 511 bytes, the ATmega2560 DIY part's 256-byte ring 255.
inline constexpr int kPaperTxBuffer = 511;
inline constexpr int kDiyTxBuffer = 255;

struct DeviceDescription {
  std::vector<DevicePart> parts;  // parents before children
  // Speed of every link (the host's and those between parts), bits per second, 10 bits a byte (8N1):
  // describe_device takes the kit's (Kit::link_baud; its speed names the parts' board, core/device/kit.h,
  // and so tx_buffer). The simulator models it with FaultSpec::link_speed (0: no speed to model).
  int link_baud = 0;
  // Bytes a part's UART transmit buffer holds (with link_baud > 0): bytes sent into a full one are lost,
  // and a part answers a poll with no more than it has room for (tg_board_ops::tx_room).
  int tx_buffer = kPaperTxBuffer;
  int index_of(uint32_t id) const;
  int joint_count() const;
};

// Part id the simulator gives plan part `plan_index` (a hash of its label and index; never 0).
uint32_t simulated_part_id(const Plan& plan, int plan_index);

// Builds the physical device of a plan. Errors (naming the plan part) for a part whose parent is not
// earlier in the list, a splitter type missing from the kit, an outlet out of range, two parts in one
// outlet, or more than one part plugged into the host.
Result<DeviceDescription> describe_device(const Plan& plan);

// Adds `count` free joints (labels "F1", "F2", ...; core/device/device_binding.h: joints beside the plan's
// tree that drive blend shapes), each plugged into a different leaf joint of the device, the last leaves
// first, or into the host when the device is empty. Errors: fewer free outlets than `count`.
Status add_free_joints(DeviceDescription& device, int count);

}  // namespace tangible::hw
