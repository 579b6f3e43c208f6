#include "io/calibration_json.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

namespace tangible::io {

std::string calibration_to_json_text(const DeviceCalibration& calibration) {
  nlohmann::json j;
  j["format"] = "tangible-calibration";
  j["version"] = 1;
  j["parts"] = nlohmann::json::array();
  for (const auto& [id, c] : calibration.parts) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "%08x", id);
    nlohmann::json p;
    p["id"] = hex;
    for (int i = 0; i < 4; ++i) {
      p["zero_degrees"].push_back(c.zero[i] * 180.0 / std::numbers::pi);
      p["polarity"].push_back(c.polarity[i] < 0 ? -1 : 1);
    }
    j["parts"].push_back(p);
  }
  return j.dump(2) + "\n";
}

Result<DeviceCalibration> parse_calibration(const std::string& text, const std::string& where) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return Error{where + ": not JSON"};
  if (j.value("format", "") != "tangible-calibration")
    return Error{where + ": format is not tangible-calibration"};
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() != 1)
    return Error{where + ": version must be 1"};
  if (!j.contains("parts") || !j["parts"].is_array()) return Error{where + ": parts must be an array"};
  DeviceCalibration out;
  for (size_t k = 0; k < j["parts"].size(); ++k) {
    const nlohmann::json& p = j["parts"][k];
    const std::string at = where + ": parts/" + std::to_string(k);
    if (!p.is_object() || !p.contains("id") || !p["id"].is_string())
      return Error{at + ": id must be a hex string"};
    const std::string hex = p["id"].get<std::string>();
    char* end = nullptr;
    const unsigned long id = std::strtoul(hex.c_str(), &end, 16);
    if (hex.empty() || *end != '\0' || id == 0 || id > 0xFFFFFFFFul)
      return Error{at + ": id '" + hex + "' is not a part id"};
    JointCalibration c;
    for (const char* key : {"zero_degrees", "polarity"}) {
      if (!p.contains(key) || !p[key].is_array() || p[key].size() != 4)
        return Error{at + ": " + key + " must hold 4 numbers"};
      for (int i = 0; i < 4; ++i) {
        if (!p[key][i].is_number())
          return Error{at + ": " + key + "/" + std::to_string(i) + " is not a number"};
        const double v = p[key][i].get<double>();
        if (!std::isfinite(v)) return Error{at + ": " + key + "/" + std::to_string(i) + " is not finite"};
        if (std::string(key) == "polarity") {
          if (v != 1 && v != -1) return Error{at + ": polarity/" + std::to_string(i) + " must be 1 or -1"};
          c.polarity[i] = v;
        } else {
          c.zero[i] = v * std::numbers::pi / 180.0;
        }
      }
    }
    if (!out.parts.emplace(static_cast<uint32_t>(id), c).second)
      return Error{at + ": part " + hex + " listed twice"};
  }
  return out;
}

Status write_calibration(const DeviceCalibration& calibration, const std::string& path) {
  std::ofstream f(path);
  if (!f) return Error{path + ": cannot create"};
  f << calibration_to_json_text(calibration);
  if (!f) return Error{path + ": write failed"};
  return {};
}

Result<DeviceCalibration> read_calibration(const std::string& path) {
  std::ifstream f(path);
  if (!f) return Error{path + ": cannot open"};
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_calibration(ss.str(), path);
}

}  // namespace tangible::io
