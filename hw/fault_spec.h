// FaultSpec: the faults the device simulator injects, as parsed from a command-line spec such as
//   "corrupt=1%,drop=1%,unplug=3,links=host,seed=7"
// Keys: corrupt, drop (probability per byte; "1%" or 0.01), links=host|all (which links the byte faults
// hit: the host link only, or every link between parts too), unplug (mean seconds between unplugs of a
// random subtree; 0 = never), unplug-min, unplug-max (seconds it stays out), power (mean seconds between
// power losses of a random part with its subtree), power-min, power-max, seed, speed=kit|none (kit: the
// links carry at most the device's speed, DeviceDescription::link_baud, as a real UART chain; none, the
// default: any load arrives at once).
#pragma once

#include <cstdint>
#include <string>

#include "core/common/result.h"

namespace tangible::hw {

struct FaultSpec {
  double corrupt = 0.0;    // per byte: replaced by a different random value
  double drop = 0.0;       // per byte: lost
  bool all_links = false;  // false: the host link only
  bool link_speed = false;  // true: model the links' speed (DeviceDescription::link_baud)
  double unplug_every = 0.0, unplug_min = 0.3, unplug_max = 4.0;  // seconds
  double power_every = 0.0, power_min = 0.05, power_max = 1.0;    // seconds
  uint64_t seed = 1;
  bool any() const { return corrupt > 0 || drop > 0 || unplug_every > 0 || power_every > 0; }
};

Result<FaultSpec> parse_fault_spec(const std::string& spec);
std::string to_string(const FaultSpec& f);

}  // namespace tangible::hw
