#include "io/project_json.h"

#include "io/calibration_json.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/calibration_json.h"
#include "io/kit_json.h"

namespace tangible::io {

using nlohmann::json;
namespace fs = std::filesystem;

std::string project_path_for(const std::string& character_path) {
  fs::path p(character_path);
  return (p.parent_path() / (p.stem().string() + ".tangible.json")).string();
}

std::string resolve_project_path(const std::string& project_path, const std::string& stored) {
  if (stored.empty()) return "";
  fs::path s(stored);
  if (s.is_absolute()) return stored;
  return (fs::path(project_path).parent_path() / s).lexically_normal().string();
}

namespace {

// "morph_mapping": {"sources": [...], "rows": [...]} (project_json.h).
Result<MorphMapping> parse_morph_mapping(const json& m, const std::string& where) {
  const std::string at = where + ": morph_mapping";
  if (!m.is_object()) return Error{at + ": expected {\"sources\": [...], \"rows\": [...]}"};
  MorphMapping out;
  if (m.contains("sources")) {
    if (!m["sources"].is_array()) return Error{at + ".sources: expected an array"};
    for (size_t i = 0; i < m["sources"].size(); ++i) {
      const json& s = m["sources"][i];
      const std::string si = at + ".sources[" + std::to_string(i) + "]";
      if (!s.is_object() || !s.contains("kind") || !s["kind"].is_string())
        return Error{si + ": expected {\"kind\": \"slider\", \"index\": 0}"};
      MorphSource src;
      if (!parse_morph_source_kind(s["kind"].get<std::string>(), src.kind))
        return Error{si + ".kind: unknown kind \"" + s["kind"].get<std::string>() +
                     "\" (free joint, plan joint, slider, pose joint)"};
      if (!s.contains("index") || !s["index"].is_number_integer() || s["index"].get<int>() < 0)
        return Error{si + ".index: expected an integer >= 0"};
      src.index = s["index"].get<int>();
      out.sources.push_back(src);
    }
  }
  if (m.contains("rows")) {
    if (!m["rows"].is_array()) return Error{at + ".rows: expected an array"};
    for (size_t i = 0; i < m["rows"].size(); ++i) {
      const json& r = m["rows"][i];
      const std::string ri = at + ".rows[" + std::to_string(i) + "]";
      if (!r.is_object()) return Error{ri + ": expected an object"};
      MorphMappingRow row;
      if (!r.contains("source") || !r["source"].is_number_integer() || r["source"].get<int>() < 0 ||
          r["source"].get<size_t>() >= out.sources.size())
        return Error{ri + ".source: expected the index of one of the " + std::to_string(out.sources.size()) +
                     " sources"};
      row.source = r["source"].get<int>();
      if (!r.contains("angle") || !r["angle"].is_string() || !parse_morph_angle(r["angle"].get<std::string>(), row.angle))
        return Error{ri + ".angle: expected \"twist 1\", \"bend a\", \"bend b\", \"twist 2\" or \"twist\""};
      if (!r.contains("channel") || !r["channel"].is_number_integer() || r["channel"].get<int>() < 0)
        return Error{ri + ".channel: expected a morph channel index >= 0"};
      row.channel = r["channel"].get<int>();
      for (auto [name, value] : {std::pair<const char*, double*>{"angle_zero", &row.angle_zero},
                                 {"angle_one", &row.angle_one}}) {
        if (!r.contains(name) || !r[name].is_number() || !std::isfinite(r[name].get<double>()))
          return Error{ri + "." + name + ": expected a finite angle in radians"};
        *value = r[name].get<double>();
      }
      if (std::abs(row.angle_one - row.angle_zero) < 1e-6)
        return Error{ri + ": angle_one must differ from angle_zero (by 1e-6 rad at least)"};
      out.rows.push_back(row);
    }
  }
  return out;
}

json morph_mapping_to_json(const MorphMapping& m, const std::vector<std::string>& channel_names) {
  json j;
  j["sources"] = json::array();
  for (const MorphSource& s : m.sources)
    j["sources"].push_back({{"kind", morph_source_kind_name(s.kind)}, {"index", s.index}});
  j["rows"] = json::array();
  for (const MorphMappingRow& r : m.rows) {
    json row = {{"source", r.source}, {"angle", morph_angle_name(r.angle)}, {"channel", r.channel}};
    if (r.channel >= 0 && static_cast<size_t>(r.channel) < channel_names.size())
      row["target"] = channel_names[r.channel];
    row["angle_zero"] = r.angle_zero;
    row["angle_one"] = r.angle_one;
    j["rows"].push_back(std::move(row));
  }
  return j;
}

}  // namespace

namespace {

// "hand_poses": [{"rotations": [[w,x,y,z], ...], "translations": [[x,y,z], ...]}, ...] (project_json.h).
Result<std::vector<Project::HandPose>> parse_hand_poses(const json& a, const std::string& where) {
  const std::string at = where + ": hand_poses";
  if (!a.is_array()) return Error{at + ": expected an array of poses"};
  std::vector<Project::HandPose> out;
  const auto numbers = [](const json& v, size_t n, double* out_values) {
    if (!v.is_array() || v.size() != n) return false;
    for (size_t k = 0; k < n; ++k) {
      if (!v[k].is_number()) return false;
      out_values[k] = v[k].get<double>();
      if (!std::isfinite(out_values[k])) return false;
    }
    return true;
  };
  for (size_t i = 0; i < a.size(); ++i) {
    const std::string here = at + "[" + std::to_string(i) + "]";
    const json& o = a[i];
    if (!o.is_object() || !o.contains("rotations") || !o["rotations"].is_array() ||
        !o.contains("translations") || !o["translations"].is_array())
      return Error{here + ": expected {\"rotations\": [...], \"translations\": [...]}"};
    if (o["rotations"].size() != o["translations"].size())
      return Error{here + ": " + std::to_string(o["rotations"].size()) + " rotations but " +
                   std::to_string(o["translations"].size()) + " translations"};
    Project::HandPose h;
    for (size_t k = 0; k < o["rotations"].size(); ++k) {
      double q[4];
      if (!numbers(o["rotations"][k], 4, q) || q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] < 1e-12)
        return Error{here + ".rotations[" + std::to_string(k) + "]: expected a quaternion [w, x, y, z]"};
      h.rotations.push_back(Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized());
      double t[3];
      if (!numbers(o["translations"][k], 3, t))
        return Error{here + ".translations[" + std::to_string(k) + "]: expected [x, y, z]"};
      h.translations.emplace_back(t[0], t[1], t[2]);
    }
    out.push_back(std::move(h));
  }
  return out;
}

}  // namespace

Result<Project> parse_project(const std::string& text, const std::string& where) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) return Error{where + ": not valid JSON"};
  if (!j.is_object()) return Error{where + ": expected a JSON object"};
  if (j.value("format", "") != "tangible-project") return Error{where + ": format: expected \"tangible-project\""};
  if (!j.contains("version") || !j["version"].is_number_integer())
    return Error{where + ": version: expected an integer"};
  if (j["version"].get<int>() > kProjectFormatVersion)
    return Error{where + ": version " + std::to_string(j["version"].get<int>()) +
                 " is newer than this program reads (" + std::to_string(kProjectFormatVersion) + ")"};
  Project p;
  if (!j.contains("character") || !j["character"].is_string() || j["character"].get<std::string>().empty())
    return Error{where + ": character: expected the character's file name"};
  p.character = j["character"].get<std::string>();
  if (j.contains("kit") && !j["kit"].is_null()) {
    auto kit = parse_kit(j["kit"].dump(), where + ": kit");
    if (!kit) return Error{kit.error()};
    p.kit = std::move(kit.value());
  }
  const auto string_field = [&](const char* name, std::string& out) -> Status {
    if (!j.contains(name) || j[name].is_null()) return {};
    if (!j[name].is_string()) return Error{where + ": " + name + ": expected a string"};
    out = j[name].get<std::string>();
    return {};
  };
  if (Status s = string_field("kit_source", p.kit_source); !s) return Error{s.error()};
  if (Status s = string_field("plan", p.plan); !s) return Error{s.error()};
  if (j.contains("sample_clips")) {
    if (!j["sample_clips"].is_array()) return Error{where + ": sample_clips: expected an array of clip names"};
    for (size_t i = 0; i < j["sample_clips"].size(); ++i) {
      if (!j["sample_clips"][i].is_string())
        return Error{where + ": sample_clips[" + std::to_string(i) + "]: expected a clip name"};
      p.sample_clips.push_back(j["sample_clips"][i].get<std::string>());
    }
  }
  if (j.contains("reduction_seconds")) {
    if (!j["reduction_seconds"].is_number() || j["reduction_seconds"].get<double>() < 0)
      return Error{where + ": reduction_seconds: expected a number of seconds >= 0"};
    p.reduction_seconds = j["reduction_seconds"].get<double>();
  }
  if (j.contains("curve") && !j["curve"].is_null()) {
    if (!j["curve"].is_array()) return Error{where + ": curve: expected an array of points"};
    for (size_t i = 0; i < j["curve"].size(); ++i) {
      const json& c = j["curve"][i];
      const std::string at = where + ": curve[" + std::to_string(i) + "]";
      if (!c.is_object() || !c.contains("joints") || !c["joints"].is_number_integer() ||
          c["joints"].get<int>() < 0)
        return Error{at + ": expected {\"joints\": n >= 0, \"error\": ..., \"ratio\": ...}"};
      CurvePoint point;
      point.joints = c["joints"].get<int>();
      for (auto [name, out] : {std::pair<const char*, double*>{"error", &point.error},
                               {"ratio", &point.ratio},
                               {"position_ratio", &point.position_ratio},
                               {"greedy_ratio", &point.greedy_ratio}}) {
        if (!c.contains(name)) continue;
        if (!c[name].is_number()) return Error{at + ": " + name + ": expected a number"};
        *out = c[name].get<double>();
      }
      p.curve.push_back(point);
    }
  }
  if (j.contains("morph_mapping") && !j["morph_mapping"].is_null()) {
    auto m = parse_morph_mapping(j["morph_mapping"], where);
    if (!m) return Error{m.error()};
    p.morph_mapping = std::move(m.value());
  }
  if (j.contains("sample_pose_source") && !j["sample_pose_source"].is_null()) {
    const json& src = j["sample_pose_source"];
    const std::string at = where + ": sample_pose_source";
    if (!src.is_object() || !src.contains("kind") || !src["kind"].is_string())
      return Error{at + ": expected {\"kind\": \"clips\"|\"library\"|\"file\", \"path\": ...}"};
    p.sample_pose_kind = src["kind"].get<std::string>();
    if (p.sample_pose_kind != "clips" && p.sample_pose_kind != "library" && p.sample_pose_kind != "file")
      return Error{at + ": kind: expected \"clips\", \"library\" or \"file\", not \"" + p.sample_pose_kind +
                   "\""};
    if (p.sample_pose_kind == "file") {
      if (!src.contains("path") || !src["path"].is_string() || src["path"].get<std::string>().empty())
        return Error{at + ": path: expected the glTF file whose clips give the sample poses"};
      p.sample_pose_path = src["path"].get<std::string>();
    }
  }
  if (j.contains("calibration")) {
    p.calibration_json = j["calibration"].dump();
    if (!j["calibration"].is_null())  // checked here, so that a bad one is named when the project opens
      if (auto c = parse_calibration(p.calibration_json, where + ": calibration"); !c) return Error{c.error()};
  }
  if (j.contains("takes")) p.takes_json = j["takes"].dump();
  if (j.contains("hand_poses") && !j["hand_poses"].is_null()) {
    auto poses = parse_hand_poses(j["hand_poses"], where);
    if (!poses) return Error{poses.error()};
    p.hand_poses = std::move(poses.value());
  }
  return p;
}

Result<Project> read_project(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open"};
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_project(ss.str(), path);
}

std::string project_to_json_text(const Project& p) {
  json j;
  j["format"] = "tangible-project";
  j["version"] = kProjectFormatVersion;
  j["character"] = p.character;
  j["kit"] = p.kit ? json::parse(kit_to_json_text(*p.kit)) : json(nullptr);
  j["kit_source"] = p.kit_source;
  j["plan"] = p.plan;
  j["sample_clips"] = p.sample_clips;
  j["reduction_seconds"] = p.reduction_seconds;
  j["curve"] = json::array();
  for (const CurvePoint& c : p.curve)
    j["curve"].push_back({{"joints", c.joints},
                          {"error", c.error},
                          {"ratio", c.ratio},
                          {"position_ratio", c.position_ratio},
                          {"greedy_ratio", c.greedy_ratio}});
  if (!p.morph_mapping.sources.empty() || !p.morph_mapping.rows.empty())
    j["morph_mapping"] = morph_mapping_to_json(p.morph_mapping, p.morph_channel_names);
  if (!p.sample_pose_kind.empty()) {
    j["sample_pose_source"] = {{"kind", p.sample_pose_kind}};
    if (p.sample_pose_kind == "file") j["sample_pose_source"]["path"] = p.sample_pose_path;
  }
  j["calibration"] = json::parse(p.calibration_json, nullptr, false);
  if (j["calibration"].is_discarded()) j["calibration"] = nullptr;
  j["takes"] = json::parse(p.takes_json, nullptr, false);
  if (j["takes"].is_discarded()) j["takes"] = json::array();
  if (!p.hand_poses.empty()) {
    json poses = json::array();
    for (const Project::HandPose& h : p.hand_poses) {
      json r = json::array(), t = json::array();
      for (const Eigen::Quaterniond& q : h.rotations) r.push_back({q.w(), q.x(), q.y(), q.z()});
      for (const Eigen::Vector3d& v : h.translations) t.push_back({v.x(), v.y(), v.z()});
      poses.push_back({{"rotations", std::move(r)}, {"translations", std::move(t)}});
    }
    j["hand_poses"] = std::move(poses);
  }
  return j.dump(2) + "\n";
}

Status write_project(const Project& project, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return Error{path + ": cannot write (folder missing or read-only?)"};
  out << project_to_json_text(project);
  if (!out) return Error{path + ": write failed"};
  return {};
}

}  // namespace tangible::io
