#include "hw/fault_spec.h"

#include <cstdlib>
#include <sstream>

namespace tangible::hw {

namespace {
bool parse_number(std::string v, double& out) {
  bool percent = !v.empty() && v.back() == '%';
  if (percent) v.pop_back();
  if (v.empty()) return false;
  char* end = nullptr;
  out = std::strtod(v.c_str(), &end);
  if (end != v.c_str() + v.size()) return false;
  if (percent) out /= 100.0;
  return true;
}
}  // namespace

Result<FaultSpec> parse_fault_spec(const std::string& spec) {
  FaultSpec f;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos) return Error{"--faults: '" + item + "' is not key=value"};
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key == "links") {
      if (value != "host" && value != "all")
        return Error{"--faults: links must be host or all, not '" + value + "'"};
      f.all_links = value == "all";
      continue;
    }
    if (key == "speed") {
      if (value != "kit" && value != "none")
        return Error{"--faults: speed must be kit or none, not '" + value + "'"};
      f.link_speed = value == "kit";
      continue;
    }
    double x = 0;
    if (!parse_number(value, x) || x < 0)
      return Error{"--faults: " + key + ": '" + value + "' is not a number >= 0"};
    if (key == "corrupt" || key == "drop") {
      if (x > 1) return Error{"--faults: " + key + ": " + value + " is not a probability"};
      (key == "corrupt" ? f.corrupt : f.drop) = x;
    } else if (key == "unplug")
      f.unplug_every = x;
    else if (key == "unplug-min")
      f.unplug_min = x;
    else if (key == "unplug-max")
      f.unplug_max = x;
    else if (key == "power")
      f.power_every = x;
    else if (key == "power-min")
      f.power_min = x;
    else if (key == "power-max")
      f.power_max = x;
    else if (key == "seed")
      f.seed = static_cast<uint64_t>(x);
    else
      return Error{"--faults: unknown key '" + key + "'"};
  }
  if (f.unplug_min > f.unplug_max) return Error{"--faults: unplug-min > unplug-max"};
  if (f.power_min > f.power_max) return Error{"--faults: power-min > power-max"};
  return f;
}

std::string to_string(const FaultSpec& f) {
  std::ostringstream o;
  o << "corrupt=" << f.corrupt << ",drop=" << f.drop << ",links=" << (f.all_links ? "all" : "host")
    << ",unplug=" << f.unplug_every << ",unplug-min=" << f.unplug_min << ",unplug-max=" << f.unplug_max
    << ",power=" << f.power_every << ",power-min=" << f.power_min << ",power-max=" << f.power_max
    << ",seed=" << f.seed << ",speed=" << (f.link_speed ? "kit" : "none");
  return o.str();
}

}  // namespace tangible::hw
