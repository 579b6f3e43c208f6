#include "io/plan_json.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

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
      w[i] = uint32_t(block[4 * i]) << 24 | uint32_t(block[4 * i + 1]) << 16 |
             uint32_t(block[4 * i + 2]) << 8 | uint32_t(block[4 * i + 3]);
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
  for (int i = 0; i < sk.joint_count(); ++i)
    joints.push_back({{"node", sk.gltf_nodes[i]}, {"name", sk.names[i]}});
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
    att.push_back({{"node", node(a.joint)},
                   {"name", name(a.joint)},
                   {"joint", a.joint},
                   {"anchor_node", node(a.anchor)},
                   {"anchor_name", name(a.anchor)},
                   {"anchor", a.anchor}});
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

namespace {

// The redundant fields of the file (a part's node and name, a splitter's name, an attachment's nodes) must
// agree with the indices they repeat; checked after validate_plan, so every index is in range.
Status cross_check_plan_fields(const OrderedJson& j, const Plan& plan,
                               const std::vector<std::string>& joint_names) {
  auto node_of = [&](int joint) { return joint >= 0 ? plan.joint_nodes[joint] : -1; };
  auto fail = [](const std::string& field, const std::string& what) { return Error{field + ": " + what}; };
  for (size_t i = 0; i < plan.parts.size(); ++i) {
    const OrderedJson& o = j["parts"][i];
    const PlanPart& p = plan.parts[i];
    const std::string f = "parts[" + std::to_string(i) + "]";
    if (!o.contains("node") || !o["node"].is_number_integer())
      return fail(f + ".node", "expected an integer");
    const long long node = o["node"].get<long long>();
    if (node != node_of(p.joint))
      return fail(f + ".node",
                  std::to_string(node) + " is not the node of joint " + std::to_string(p.joint) + " (" +
                      (p.joint >= 0 ? "node " + std::to_string(node_of(p.joint)) : std::string("none")) +
                      ")");
    if (o.contains("name") && p.joint >= 0 && o["name"] != joint_names[p.joint])
      return fail(f + ".name", o["name"].dump() + " is not the name of joint " + std::to_string(p.joint) +
                                   " (\"" + joint_names[p.joint] + "\")");
    if (p.kind == PartKind::kSplitter && p.splitter_type >= 0 && o.contains("splitter") &&
        o["splitter"] != plan.kit.splitters[p.splitter_type].name)
      return fail(f + ".splitter", o["splitter"].dump() + " is not the name of splitter_index " +
                                       std::to_string(p.splitter_type) + " (\"" +
                                       plan.kit.splitters[p.splitter_type].name + "\")");
  }
  for (size_t a = 0; a < plan.attachments.size(); ++a) {
    const OrderedJson& o = j["attachments"][a];
    const std::string f = "attachments[" + std::to_string(a) + "]";
    for (auto [key, joint] : {std::pair<const char*, int>{"node", plan.attachments[a].joint},
                              {"anchor_node", plan.attachments[a].anchor}})
      if (o.contains(key) && o[key] != node_of(joint))
        return fail(f + "." + key, o[key].dump() + " is not the node of joint " + std::to_string(joint) +
                                       " (node " + std::to_string(node_of(joint)) + ")");
  }
  return {};
}

}  // namespace

Result<Plan> parse_plan(const std::string& text, const std::string& where) {
  OrderedJson j;
  try {
    j = OrderedJson::parse(text);
  } catch (const std::exception& e) {
    return Error{where + ": not valid JSON (" + std::string(e.what()) + ")"};
  }
  Reader r{where, ""};
  auto fail = [&](const std::string& field, const std::string& what) {
    return Error{where + ": " + field + ": " + what};
  };
  if (!j.is_object()) return Error{where + ": expected a JSON object"};
  if (!j.contains("format") || j["format"] != "tangible-plan")
    return Error{where + ": format: expected \"tangible-plan\""};
  int version = 0;
  if (!r.get_int(j, "version", "plan", &version)) return Error{r.error};
  if (version > kPlanFormatVersion || version < 1)
    return Error{where + ": version: " + std::to_string(version) +
                 " is not a plan version this program reads (1.." + std::to_string(kPlanFormatVersion) + ")"};
  Plan plan;
  if (j.contains("rig") && j["rig"].is_object()) {
    plan.rig_path = j["rig"].value("path", "");
    plan.rig_sha256 = j["rig"].value("sha256", "");
  }
  if (!j.contains("kit")) return Error{where + ": kit: missing"};
  Result<Kit> kit = parse_kit(j["kit"].dump(), where + ": kit");
  if (!kit) return Error{kit.error()};
  plan.kit = *kit;

  // The skeleton block: joint order and glTF nodes, which parts, attachments and samples refer to.
  if (!j.contains("skeleton") || !j["skeleton"].is_object() || !j["skeleton"].contains("joints") ||
      !j["skeleton"]["joints"].is_array() || j["skeleton"]["joints"].empty())
    return fail("skeleton.joints", "expected a non-empty array");
  std::vector<std::string> joint_names;
  std::map<int, int> joint_of_node;
  for (size_t i = 0; i < j["skeleton"]["joints"].size(); ++i) {
    const OrderedJson& o = j["skeleton"]["joints"][i];
    const std::string f = "skeleton.joints[" + std::to_string(i) + "]";
    if (!o.is_object()) return fail(f, "expected an object");
    int node = -1;
    if (!r.get_int(o, "node", f, &node)) return Error{r.error};
    if (node < 0) return fail(f + ".node", std::to_string(node) + " is not a glTF node index");
    if (const auto [it, fresh] = joint_of_node.emplace(node, static_cast<int>(i)); !fresh)
      return fail(f + ".node",
                  std::to_string(node) + " is also joint " + std::to_string(it->second) + "'s node");
    plan.joint_nodes.push_back(node);
    joint_names.push_back(o.value("name", ""));
  }

  if (!j.contains("parts") || !j["parts"].is_array()) return Error{where + ": parts: expected an array"};
  std::map<int, size_t> part_with_id;
  for (size_t i = 0; i < j["parts"].size(); ++i) {
    const OrderedJson& o = j["parts"][i];
    const std::string f = "parts[" + std::to_string(i) + "]";
    if (!o.is_object()) return Error{where + ": " + f + ": expected an object"};
    PlanPart p;
    int id = -1;
    if (!r.get_int(o, "id", f, &id)) return Error{r.error};
    if (const auto [it, fresh] = part_with_id.emplace(id, i); !fresh)
      return fail(f + ".id",
                  std::to_string(id) + " is also the id of parts[" + std::to_string(it->second) + "]");
    if (id != static_cast<int>(i))
      return fail(f + ".id", std::to_string(id) + " is not the part's position " + std::to_string(i) +
                                 " (parent refers to parts by position)");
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
    if (p.kind == PartKind::kJoint) {
      if (!o.contains("pre") || !r.get_quat(o["pre"], f + ".pre", &p.pre) || !o.contains("post") ||
          !r.get_quat(o["post"], f + ".post", &p.post) || !o.contains("rest_rotation") ||
          !r.get_quat(o["rest_rotation"], f + ".rest_rotation", &p.rest_rotation))
        return Error{r.error.empty() ? where + ": " + f + ": pre, post and rest_rotation are required"
                                     : r.error};
    } else {
      if (!r.get_int(o, "splitter_index", f, &p.splitter_type)) return Error{r.error};
      p.phantom = o.value("phantom", false);
      if (!o.contains("orientation") || !r.get_quat(o["orientation"], f + ".orientation", &p.orientation))
        return Error{r.error.empty() ? where + ": " + f + ".orientation: missing" : r.error};
    }
    plan.parts.push_back(p);
  }
  if (j.contains("attachments")) {
    if (!j["attachments"].is_array()) return fail("attachments", "expected an array");
    for (size_t i = 0; i < j["attachments"].size(); ++i) {
      const std::string f = "attachments[" + std::to_string(i) + "]";
      PlanAttachment a;
      if (!r.get_int(j["attachments"][i], "joint", f, &a.joint) ||
          !r.get_int(j["attachments"][i], "anchor", f, &a.anchor))
        return Error{r.error};
      plan.attachments.push_back(a);
    }
  }
  if (!j.contains("samples") || !j["samples"].is_array())
    return Error{where + ": samples: expected an array"};
  for (size_t i = 0; i < j["samples"].size(); ++i) {
    const OrderedJson& o = j["samples"][i];
    const std::string f = "samples[" + std::to_string(i) + "]";
    PlanSample s;
    if (!r.get_int(o, "clip", f, &s.clip) || !r.get_num(o, "time", f, &s.time) ||
        !r.get_num(o, "error", f, &s.error))
      return Error{r.error};
    s.clip_name = o.value("clip_name", "");
    s.position_error = o.value("position_error", 0.0);
    if (!o.contains("rotations") || !o["rotations"].is_object())
      return Error{where + ": " + f + ".rotations: expected an object"};
    // Keyed by glTF node: every skeleton joint, each once, stored in joint order.
    s.local_rotations.assign(plan.joint_nodes.size(), Eigen::Quaterniond::Identity());
    std::vector<bool> seen(plan.joint_nodes.size(), false);
    for (auto it = o["rotations"].begin(); it != o["rotations"].end(); ++it) {
      const std::string field = f + ".rotations." + it.key();
      size_t used = 0;
      int node = -1;
      try {
        node = std::stoi(it.key(), &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != it.key().size() || !joint_of_node.count(node))
        return fail(field, "\"" + it.key() + "\" is not the node of a joint in skeleton.joints");
      const int joint = joint_of_node[node];
      if (seen[joint]) return fail(field, "a second rotation for joint " + std::to_string(joint));
      if (!r.get_quat(it.value(), field, &s.local_rotations[joint])) return Error{r.error};
      seen[joint] = true;
    }
    for (size_t joint = 0; joint < seen.size(); ++joint)
      if (!seen[joint])
        return fail(f + ".rotations", "no rotation for joint " + std::to_string(joint) + " (node " +
                                          std::to_string(plan.joint_nodes[joint]) + ", \"" +
                                          joint_names[joint] + "\"); every joint needs one");
    if (o.contains("device_rotations") && o["device_rotations"].is_array()) {
      for (size_t k = 0; k < o["device_rotations"].size(); ++k) {
        Eigen::Quaterniond q;
        if (!r.get_quat(o["device_rotations"][k], f + ".device_rotations[" + std::to_string(k) + "]", &q))
          return Error{r.error};
        s.device_rotations.push_back(q);
      }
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
  if (Status st = validate_plan(plan); !st) return Error{where + ": " + st.error()};
  if (Status st = cross_check_plan_fields(j, plan, joint_names); !st) return Error{where + ": " + st.error()};
  return plan;
}

Result<Plan> read_plan(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open the plan file"};
  std::stringstream ss;
  ss << in.rdbuf();
  Result<Plan> plan = parse_plan(ss.str(), path);
  if (!plan || plan->rig_path.empty() || plan->rig_sha256.empty()) return plan;
  // The rig may have been re-exported since (a warning, not an error). A relative rig path is tried from the
  // working folder, then from the plan's folder.
  std::filesystem::path rig = plan->rig_path;
  std::error_code ec;
  if (rig.is_relative() && !std::filesystem::exists(rig, ec))
    rig = std::filesystem::path(path).parent_path() / plan->rig_path;
  const std::string actual = sha256_file(rig.string());
  if (!actual.empty() && actual != plan->rig_sha256)
    plan->warnings.push_back(path + ": rig.sha256: " + plan->rig_path +
                             " is not the file the plan was made for (its SHA-256 is " +
                             actual.substr(0, 12) + "..., the plan says " + plan->rig_sha256.substr(0, 12) +
                             "...); if its joints changed, make the plan again");
  return plan;
}

}  // namespace tangible::io
