#include "io/plan_json.h"

#include <array>
#include <cstdint>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/kit_json.h"

namespace tangible::io {
namespace {

using OrderedJson = nlohmann::ordered_json;  // keeps the documented key order when writing

OrderedJson quat(const Eigen::Quaterniond& q) { return {q.x(), q.y(), q.z(), q.w()}; }

// SHA-256 (FIPS 180-4).
struct Sha256 {
  std::array<uint32_t, 8> h = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                               0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  std::array<uint8_t, 64> block{};
  size_t used = 0;
  uint64_t bits = 0;
  static uint32_t rotr(uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }
  void compress() {
    static const uint32_t k[64] = {
        0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
        0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
        0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
        0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
        0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
        0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
        0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
        0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};
    uint32_t w[64];
    for (int i = 0; i < 16; ++i)
      w[i] = uint32_t(block[4 * i]) << 24 | uint32_t(block[4 * i + 1]) << 16 | uint32_t(block[4 * i + 2]) << 8 |
             uint32_t(block[4 * i + 3]);
    for (int i = 16; i < 64; ++i) {
      const uint32_t s0 = rotr(w[i - 15], 7) ^ rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
      const uint32_t s1 = rotr(w[i - 2], 17) ^ rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
      w[i] = w[i - 16] + s0 + w[i - 7] + s1;
    }
    uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], hh = h[7];
    for (int i = 0; i < 64; ++i) {
      const uint32_t t1 = hh + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) + k[i] + w[i];
      const uint32_t t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
      hh = g, g = f, f = e, e = d + t1, d = c, c = b, b = a, a = t1 + t2;
    }
    h[0] += a, h[1] += b, h[2] += c, h[3] += d, h[4] += e, h[5] += f, h[6] += g, h[7] += hh;
  }
  void update(const uint8_t* p, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      block[used++] = p[i];
      bits += 8;
      if (used == 64) compress(), used = 0;
    }
  }
  std::string hex() {
    const uint64_t total = bits;
    const uint8_t one = 0x80, zero = 0;
    update(&one, 1);
    while (used != 56) update(&zero, 1);
    for (int i = 7; i >= 0; --i) {
      const uint8_t b = uint8_t(total >> (8 * i));
      update(&b, 1);
    }
    static const char* digits = "0123456789abcdef";
    std::string out;
    for (uint32_t x : h)
      for (int i = 7; i >= 0; --i) out += digits[(x >> (4 * i)) & 15];
    return out;
  }
};

}  // namespace

std::string sha256_hex(const std::string& bytes) {
  Sha256 s;
  s.update(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  return s.hex();
}

std::string sha256_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::stringstream ss;
  ss << in.rdbuf();
  return sha256_hex(ss.str());
}

std::string plan_to_json_text(const Plan& plan, const Rig& rig) {
  const Skeleton& sk = rig.skeleton;
  auto node = [&](int j) { return j >= 0 && j < sk.joint_count() ? sk.gltf_nodes[j] : -1; };
  auto name = [&](int j) { return j >= 0 && j < sk.joint_count() ? sk.names[j] : std::string(); };
  OrderedJson j;
  j["format"] = "tangible-plan";
  j["version"] = kPlanFormatVersion;
  std::string sha = plan.rig_sha256;
  if (sha.empty() && !plan.rig_path.empty()) sha = sha256_file(plan.rig_path);
  j["rig"] = {{"path", plan.rig_path}, {"sha256", sha}};
  j["kit"] = OrderedJson::parse(kit_to_json_text(plan.kit));
  OrderedJson joints = OrderedJson::array();
  for (int i = 0; i < sk.joint_count(); ++i) joints.push_back({{"node", sk.gltf_nodes[i]}, {"name", sk.names[i]}});
  j["skeleton"] = {{"joints", joints}};
  OrderedJson parts = OrderedJson::array();
  for (size_t i = 0; i < plan.parts.size(); ++i) {
    const PlanPart& p = plan.parts[i];
    OrderedJson o;
    o["id"] = static_cast<int>(i);
    o["node"] = node(p.joint);  // first "node"-named field: the glTF node the part stands for
    o["type"] = p.kind == PartKind::kJoint ? "joint" : "splitter";
    o["label"] = p.label;
    o["name"] = name(p.joint);
    o["joint"] = p.joint;
    o["parent"] = p.parent;
    o["parent_outlet"] = p.parent_outlet;
    if (p.kind == PartKind::kJoint) {
      o["pre"] = quat(p.pre);
      o["post"] = quat(p.post);
      o["rest_rotation"] = quat(p.rest_rotation);
    } else {
      o["splitter"] = p.splitter_type >= 0 && p.splitter_type < static_cast<int>(plan.kit.splitters.size())
                          ? plan.kit.splitters[p.splitter_type].name
                          : "";
      o["splitter_index"] = p.splitter_type;
      o["phantom"] = p.phantom;
      o["orientation"] = quat(p.orientation);
    }
    parts.push_back(o);
  }
  j["parts"] = parts;
  OrderedJson att = OrderedJson::array();
  for (const PlanAttachment& a : plan.attachments)
    att.push_back({{"node", node(a.joint)}, {"name", name(a.joint)}, {"joint", a.joint}, {"anchor_node", node(a.anchor)},
                   {"anchor_name", name(a.anchor)}, {"anchor", a.anchor}});
  j["attachments"] = att;
  OrderedJson samples = OrderedJson::array();
  for (const PlanSample& s : plan.samples) {
    OrderedJson o;
    o["clip"] = s.clip;  // glTF animation index
    o["clip_name"] = s.clip_name;
    o["time"] = s.time;
    o["error"] = s.error;
    o["position_error"] = s.position_error;
    OrderedJson rot = OrderedJson::object();
    for (size_t k = 0; k < s.local_rotations.size(); ++k)
      rot[std::to_string(node(static_cast<int>(k)))] = quat(s.local_rotations[k].normalized());
    o["rotations"] = rot;
    OrderedJson dev = OrderedJson::array();
    for (const Eigen::Quaterniond& q : s.device_rotations) dev.push_back(quat(q));
    o["device_rotations"] = dev;
    samples.push_back(o);
  }
  j["samples"] = samples;
  j["samples_available"] = plan.samples_available;
  auto ratio = [](double a, double b) { return b > 0.0 ? a / b : 0.0; };
  j["error"] = {{"total", plan.error_total},
                {"rigid", plan.error_rigid},
                {"ratio", ratio(plan.error_total, plan.error_rigid)},
                {"position_total", plan.position_error_total},
                {"position_rigid", plan.position_error_rigid},
                {"position_ratio", ratio(plan.position_error_total, plan.position_error_rigid)},
                {"position_attached_total", plan.position_error_attached_total},
                {"position_attached_rigid", plan.position_error_attached_rigid},
                {"local_search_gain", plan.local_search_gain}};
  j["timings"] = {{"joints_seconds", plan.timings.joints_seconds},
                  {"local_search_seconds", plan.timings.local_search_seconds},
                  {"splitters_seconds", plan.timings.splitters_seconds},
                  {"total_seconds", plan.timings.total_seconds}};
  return j.dump(1) + "\n";
}

Status write_plan(const Plan& plan, const Rig& rig, const std::string& path) {
  const std::string text = plan_to_json_text(plan, rig);
  std::ofstream out(path, std::ios::binary);
  if (!out) return Error{path + ": cannot write the plan file"};
  out << text;
  if (!out) return Error{path + ": write failed"};
  return {};
}

namespace {

struct Reader {
  std::string where;
  std::string error;
  bool fail(const std::string& field, const std::string& what) {
    if (error.empty()) error = where + ": " + field + ": " + what;
    return false;
  }
  bool get_int(const OrderedJson& o, const char* key, const std::string& f, int* out) {
    if (!o.contains(key) || !o[key].is_number_integer()) return fail(f + "." + key, "expected an integer");
    *out = o[key].get<int>();
    return true;
  }
  bool get_num(const OrderedJson& o, const char* key, const std::string& f, double* out) {
    if (!o.contains(key) || !o[key].is_number()) return fail(f + "." + key, "expected a number");
    *out = o[key].get<double>();
    return true;
  }
  bool get_quat(const OrderedJson& v, const std::string& f, Eigen::Quaterniond* out) {
    if (!v.is_array() || v.size() != 4) return fail(f, "expected [x, y, z, w]");
    double c[4];
    for (int i = 0; i < 4; ++i) {
      if (!v[i].is_number()) return fail(f, "expected [x, y, z, w]");
      c[i] = v[i].get<double>();
    }
    Eigen::Quaterniond q(c[3], c[0], c[1], c[2]);
    if (!(q.norm() > 1e-6) || !std::isfinite(q.norm())) return fail(f, "not a rotation (zero or non-finite)");
    *out = q.normalized();
    return true;
  }
};

}  // namespace

Result<Plan> parse_plan(const std::string& text, const std::string& where) {
  OrderedJson j;
  try {
    j = OrderedJson::parse(text);
  } catch (const std::exception& e) {
    return Error{where + ": not valid JSON (" + std::string(e.what()) + ")"};
  }
  Reader r{where, ""};
  if (!j.is_object()) return Error{where + ": expected a JSON object"};
  if (!j.contains("format") || j["format"] != "tangible-plan") return Error{where + ": format: expected \"tangible-plan\""};
  int version = 0;
  if (!r.get_int(j, "version", "plan", &version)) return Error{r.error};
  if (version > kPlanFormatVersion || version < 1)
    return Error{where + ": version: " + std::to_string(version) + " is not a plan version this program reads (1.." +
                 std::to_string(kPlanFormatVersion) + ")"};
  Plan plan;
  if (j.contains("rig") && j["rig"].is_object()) {
    plan.rig_path = j["rig"].value("path", "");
    plan.rig_sha256 = j["rig"].value("sha256", "");
  }
  if (!j.contains("kit")) return Error{where + ": kit: missing"};
  Result<Kit> kit = parse_kit(j["kit"].dump(), where + ": kit");
  if (!kit) return Error{kit.error()};
  plan.kit = *kit;
  if (!j.contains("parts") || !j["parts"].is_array()) return Error{where + ": parts: expected an array"};
  for (size_t i = 0; i < j["parts"].size(); ++i) {
    const OrderedJson& o = j["parts"][i];
    const std::string f = "parts[" + std::to_string(i) + "]";
    if (!o.is_object()) return Error{where + ": " + f + ": expected an object"};
    PlanPart p;
    const std::string type = o.value("type", "");
    if (type == "joint") {
      p.kind = PartKind::kJoint;
    } else if (type == "splitter") {
      p.kind = PartKind::kSplitter;
    } else {
      return Error{where + ": " + f + ".type: expected \"joint\" or \"splitter\""};
    }
    p.label = o.value("label", "");
    if (!r.get_int(o, "joint", f, &p.joint) || !r.get_int(o, "parent", f, &p.parent) ||
        !r.get_int(o, "parent_outlet", f, &p.parent_outlet))
      return Error{r.error};
    if (p.parent < -1 || p.parent >= static_cast<int>(i))
      return Error{where + ": " + f + ".parent: " + std::to_string(p.parent) + " is not an earlier part"};
    if (p.kind == PartKind::kJoint) {
      if (!o.contains("pre") || !r.get_quat(o["pre"], f + ".pre", &p.pre) || !o.contains("post") ||
          !r.get_quat(o["post"], f + ".post", &p.post) || !o.contains("rest_rotation") ||
          !r.get_quat(o["rest_rotation"], f + ".rest_rotation", &p.rest_rotation))
        return Error{r.error.empty() ? where + ": " + f + ": pre, post and rest_rotation are required" : r.error};
    } else {
      if (!r.get_int(o, "splitter_index", f, &p.splitter_type)) return Error{r.error};
      if (p.splitter_type < -1 || p.splitter_type >= static_cast<int>(plan.kit.splitters.size()))
        return Error{where + ": " + f + ".splitter_index: no such splitter type in the kit"};
      p.phantom = o.value("phantom", false);
      if (!o.contains("orientation") || !r.get_quat(o["orientation"], f + ".orientation", &p.orientation))
        return Error{r.error.empty() ? where + ": " + f + ".orientation: missing" : r.error};
    }
    if (p.parent >= 0 && plan.parts[p.parent].kind == PartKind::kSplitter) {
      const int st = plan.parts[p.parent].splitter_type;
      const int outlets = st >= 0 ? static_cast<int>(plan.kit.splitters[st].outlet_directions.size()) : 1;
      if (p.parent_outlet < 0 || p.parent_outlet >= outlets)
        return Error{where + ": " + f + ".parent_outlet: " + std::to_string(p.parent_outlet) + " is not an outlet of part " +
                     std::to_string(p.parent)};
    }
    plan.parts.push_back(p);
  }
  if (j.contains("attachments") && j["attachments"].is_array())
    for (const OrderedJson& a : j["attachments"]) plan.attachments.push_back({a.value("joint", -1), a.value("anchor", -1)});
  if (!j.contains("samples") || !j["samples"].is_array()) return Error{where + ": samples: expected an array"};
  for (size_t i = 0; i < j["samples"].size(); ++i) {
    const OrderedJson& o = j["samples"][i];
    const std::string f = "samples[" + std::to_string(i) + "]";
    PlanSample s;
    if (!r.get_int(o, "clip", f, &s.clip) || !r.get_num(o, "time", f, &s.time) || !r.get_num(o, "error", f, &s.error))
      return Error{r.error};
    s.clip_name = o.value("clip_name", "");
    s.position_error = o.value("position_error", 0.0);
    if (!o.contains("rotations") || !o["rotations"].is_object()) return Error{where + ": " + f + ".rotations: expected an object"};
    for (auto it = o["rotations"].begin(); it != o["rotations"].end(); ++it) {
      Eigen::Quaterniond q;
      if (!r.get_quat(it.value(), f + ".rotations." + it.key(), &q)) return Error{r.error};
      s.local_rotations.push_back(q);
    }
    if (o.contains("device_rotations") && o["device_rotations"].is_array()) {
      for (size_t k = 0; k < o["device_rotations"].size(); ++k) {
        Eigen::Quaterniond q;
        if (!r.get_quat(o["device_rotations"][k], f + ".device_rotations[" + std::to_string(k) + "]", &q))
          return Error{r.error};
        s.device_rotations.push_back(q);
      }
      if (s.device_rotations.size() != plan.parts.size())
        return Error{where + ": " + f + ".device_rotations: " + std::to_string(s.device_rotations.size()) +
                     " rotations for " + std::to_string(plan.parts.size()) + " parts"};
    }
    plan.samples.push_back(s);
  }
  plan.samples_available = j.value("samples_available", static_cast<int>(plan.samples.size()));
  if (j.contains("error") && j["error"].is_object()) {
    const OrderedJson& e = j["error"];
    plan.error_total = e.value("total", 0.0);
    plan.error_rigid = e.value("rigid", 0.0);
    plan.position_error_total = e.value("position_total", 0.0);
    plan.position_error_rigid = e.value("position_rigid", 0.0);
    plan.position_error_attached_total = e.value("position_attached_total", 0.0);
    plan.position_error_attached_rigid = e.value("position_attached_rigid", 0.0);
    plan.local_search_gain = e.value("local_search_gain", 0.0);
  }
  if (j.contains("timings") && j["timings"].is_object()) {
    const OrderedJson& t = j["timings"];
    plan.timings.joints_seconds = t.value("joints_seconds", 0.0);
    plan.timings.local_search_seconds = t.value("local_search_seconds", 0.0);
    plan.timings.splitters_seconds = t.value("splitters_seconds", 0.0);
    plan.timings.total_seconds = t.value("total_seconds", 0.0);
  }
  return plan;
}

Result<Plan> read_plan(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open the plan file"};
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_plan(ss.str(), path);
}

}  // namespace tangible::io
