#include "io/kit_json.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <numbers>

namespace tangible::io {
namespace {

using OrderedJson = nlohmann::ordered_json;  // keeps the documented key order when writing

Result<Kit> kit_from_json(const OrderedJson& j, const std::string& where) {
  auto err = [&](const std::string& field, const std::string& what) { return Error{where + ": " + field + ": " + what}; };
  if (!j.is_object()) return Error{where + ": expected a JSON object"};
  if (j.contains("format") && j["format"] != "tangible-kit") return err("format", "expected \"tangible-kit\"");
  if (!j.contains("version")) return err("version", "missing");
  if (!j["version"].is_number_integer()) return err("version", "expected an integer");
  if (j["version"].get<int>() > kKitFormatVersion)
    return err("version", std::to_string(j["version"].get<int>()) + " is newer than this program reads (" +
                              std::to_string(kKitFormatVersion) + ")");
  Kit kit;
  if (j.contains("name")) {
    if (!j["name"].is_string()) return err("name", "expected a string");
    kit.name = j["name"].get<std::string>();
  }
  if (!j.contains("joints")) return err("joints", "missing");
  if (!j["joints"].is_number_integer() || j["joints"].get<long long>() < 0 || j["joints"].get<long long>() > 1000)
    return err("joints", "expected an integer from 0 to 1000");
  kit.joints = j["joints"].get<int>();
  if (j.contains("splitters")) {
    if (!j["splitters"].is_array()) return err("splitters", "expected an array");
    for (size_t i = 0; i < j["splitters"].size(); ++i) {
      const OrderedJson& s = j["splitters"][i];
      const std::string f = "splitters[" + std::to_string(i) + "]";
      if (!s.is_object()) return err(f, "expected an object");
      SplitterType t;
      if (!s.contains("name") || !s["name"].is_string() || s["name"].get<std::string>().empty())
        return err(f + ".name", "expected a non-empty string");
      t.name = s["name"].get<std::string>();
      for (const SplitterType& other : kit.splitters)
        if (other.name == t.name) return err(f + ".name", "\"" + t.name + "\" appears twice");
      if (!s.contains("count") || !s["count"].is_number_integer() || s["count"].get<long long>() < 0 ||
          s["count"].get<long long>() > 1000)
        return err(f + ".count", "expected an integer from 0 to 1000");
      t.count = s["count"].get<int>();
      if (!s.contains("outlets") || !s["outlets"].is_array() || s["outlets"].empty())
        return err(f + ".outlets", "expected a non-empty array");
      if (s["outlets"].size() > 16) return err(f + ".outlets", "more than 16 outlets");
      for (size_t k = 0; k < s["outlets"].size(); ++k) {
        const OrderedJson& o = s["outlets"][k];
        const std::string g = f + ".outlets[" + std::to_string(k) + "]";
        if (!o.is_object()) return err(g, "expected an object");
        if (!o.contains("direction") || !o["direction"].is_array() || o["direction"].size() != 3)
          return err(g + ".direction", "expected 3 numbers");
        Eigen::Vector3d d;
        for (int c = 0; c < 3; ++c) {
          if (!o["direction"][c].is_number()) return err(g + ".direction", "expected 3 numbers");
          d[c] = o["direction"][c].get<double>();
        }
        if (!d.allFinite() || d.norm() < 1e-9) return err(g + ".direction", "must be a non-zero finite vector");
        double twist = 0.0;
        if (o.contains("twist_deg")) {
          if (!o["twist_deg"].is_number() || !std::isfinite(o["twist_deg"].get<double>()))
            return err(g + ".twist_deg", "expected a number (degrees)");
          twist = o["twist_deg"].get<double>() * std::numbers::pi / 180.0;
        }
        t.outlet_directions.push_back(d.normalized());
        t.outlet_twists.push_back(twist);
      }
      kit.splitters.push_back(t);
    }
  }
  return kit;
}

}  // namespace

Result<Kit> parse_kit(const std::string& text, const std::string& where) {
  OrderedJson j;
  try {
    j = OrderedJson::parse(text);
  } catch (const std::exception& e) {
    return Error{where + ": not valid JSON (" + std::string(e.what()) + ")"};
  }
  return kit_from_json(j, where);
}

Result<Kit> read_kit(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open the kit file"};
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_kit(ss.str(), path);
}

std::string kit_to_json_text(const Kit& kit) {
  OrderedJson j;
  j["format"] = "tangible-kit";
  j["version"] = kKitFormatVersion;
  j["name"] = kit.name;
  j["joints"] = kit.joints;
  j["splitters"] = OrderedJson::array();
  for (const SplitterType& t : kit.splitters) {
    OrderedJson s;
    s["name"] = t.name;
    s["count"] = t.count;
    s["outlets"] = OrderedJson::array();
    for (size_t k = 0; k < t.outlet_directions.size(); ++k) {
      const Eigen::Vector3d& d = t.outlet_directions[k];
      s["outlets"].push_back({{"direction", {d.x(), d.y(), d.z()}},
                              {"twist_deg", (k < t.outlet_twists.size() ? t.outlet_twists[k] : 0.0) * 180.0 / std::numbers::pi}});
    }
    j["splitters"].push_back(s);
  }
  return j.dump(2) + "\n";
}

Status write_kit(const Kit& kit, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return Error{path + ": cannot write the kit file"};
  out << kit_to_json_text(kit);
  if (!out) return Error{path + ": write failed"};
  return {};
}

}  // namespace tangible::io
