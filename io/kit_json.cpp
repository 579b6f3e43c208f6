#include "io/kit_json.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

namespace tangible::io {
namespace {

using OrderedJson = nlohmann::ordered_json;  // keeps the documented key order when writing

constexpr const char* kKitAngleNames[4] = {"twist1", "bend_a", "bend_b", "twist2"};

int kit_angle_index(const std::string& name) {
  for (int k = 0; k < 4; ++k)
    if (name == kKitAngleNames[k]) return k;
  return -1;
}

Result<Kit> kit_from_json(const OrderedJson& j, const std::string& where) {
  auto err = [&](const std::string& field, const std::string& what) {
    return Error{where + ": " + field + ": " + what};
  };
  if (!j.is_object()) return Error{where + ": expected a JSON object"};
  if (j.contains("format") && j["format"] != "tangible-kit")
    return err("format", "expected \"tangible-kit\"");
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
  if (!j["joints"].is_number_integer() || j["joints"].get<long long>() < 0 ||
      j["joints"].get<long long>() > 1000)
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
        if (!d.allFinite() || d.norm() < 1e-9)
          return err(g + ".direction", "must be a non-zero finite vector");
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
  if (j.contains("joint")) {
    const OrderedJson& jt = j["joint"];
    if (!jt.is_object()) return err("joint", "expected an object");
    if (jt.contains("angles")) {
      const OrderedJson& a = jt["angles"];
      if (!a.is_array() || a.empty()) return err("joint.angles", "expected a non-empty array of angle names");
      kit.joint.has_angle.fill(false);
      for (size_t i = 0; i < a.size(); ++i) {
        const int k = a[i].is_string() ? kit_angle_index(a[i].get<std::string>()) : -1;
        const std::string f = "joint.angles[" + std::to_string(i) + "]";
        if (k < 0) return err(f, "expected one of \"twist1\", \"bend_a\", \"bend_b\", \"twist2\"");
        if (kit.joint.has_angle[k]) return err(f, "\"" + a[i].get<std::string>() + "\" appears twice");
        kit.joint.has_angle[k] = true;
      }
    }
    if (jt.contains("limits_deg")) {
      const OrderedJson& l = jt["limits_deg"];
      if (!l.is_object()) return err("joint.limits_deg", "expected an object");
      for (const auto& [name, range] : l.items()) {
        const std::string f = "joint.limits_deg." + name;
        const int k = kit_angle_index(name);
        if (k < 0) return err(f, "not an angle (twist1, bend_a, bend_b, twist2)");
        if (!kit.joint.has_angle[k]) return err(f, "the joint has no such angle (joint.angles)");
        if (!range.is_array() || range.size() != 2 || !range[0].is_number() || !range[1].is_number())
          return err(f, "expected [min, max] in degrees");
        const double lo = range[0].get<double>(), hi = range[1].get<double>();
        if (!std::isfinite(lo) || !std::isfinite(hi) || lo > 0.0 || hi < 0.0 || lo < -180.0 || hi > 180.0)
          return err(f, "expected -180 <= min <= 0 <= max <= 180 degrees");
        kit.joint.min_angle[k] = lo * std::numbers::pi / 180.0;
        kit.joint.max_angle[k] = hi * std::numbers::pi / 180.0;
      }
    }
  }
  if (j.contains("housings")) {
    if (j["housings"] != "printed")
      return err("housings", "expected \"printed\" (bodies from `tangible parts`); leave it out for moulded parts");
    kit.printed_housings = true;
  }
  if (j.contains("link")) {
    const OrderedJson& l = j["link"];
    if (!l.is_object()) return err("link", "expected an object");
    if (l.contains("baud")) {
      if (!l["baud"].is_number_integer() || l["baud"].get<long long>() < 1200 ||
          l["baud"].get<long long>() > 4000000)
        return err("link.baud", "expected an integer from 1200 to 4000000");
      kit.link_baud = l["baud"].get<int>();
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
                              {"twist_deg", (k < t.outlet_twists.size() ? t.outlet_twists[k] : 0.0) * 180.0 /
                                                std::numbers::pi}});
    }
    j["splitters"].push_back(s);
  }
  if (!kit.joint.unrestricted()) {  // the paper's joint is the default: written only when different
    OrderedJson angles = OrderedJson::array(), limits = OrderedJson::object();
    for (int k = 0; k < 4; ++k) {
      if (!kit.joint.has_angle[k]) continue;
      angles.push_back(kKitAngleNames[k]);
      if (std::isfinite(kit.joint.min_angle[k]) || std::isfinite(kit.joint.max_angle[k]))
        limits[kKitAngleNames[k]] = {std::max(-180.0, kit.joint.min_angle[k] * 180.0 / std::numbers::pi),
                                     std::min(180.0, kit.joint.max_angle[k] * 180.0 / std::numbers::pi)};
    }
    j["joint"] = {{"angles", angles}};
    if (!limits.empty()) j["joint"]["limits_deg"] = limits;
  }
  if (kit.link_baud != kPaperLinkBaud) j["link"] = {{"baud", kit.link_baud}};
  if (kit.printed_housings) j["housings"] = "printed";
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
