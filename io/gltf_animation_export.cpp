#include "io/gltf_animation_export.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "core/rig/forward_kinematics.h"
#include "core/rig/transform.h"
#include "io/gltf_export.h"

namespace tangible::io {

namespace {

// Keeps the encoded image bytes (PNG/JPEG/...) instead of decoding them, so textures pass through unchanged.
bool keep_encoded_image(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                        const unsigned char* bytes, int size, void*) {
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::string sniff_mime(const std::vector<unsigned char>& b) {
  if (b.size() >= 8 && b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G') return "image/png";
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8) return "image/jpeg";
  if (b.size() >= 12 && std::memcmp(b.data(), "RIFF", 4) == 0 && std::memcmp(b.data() + 8, "WEBP", 4) == 0)
    return "image/webp";
  if (b.size() >= 12 && b[0] == 0xAB && b[1] == 'K' && b[2] == 'T' && b[3] == 'X') return "image/ktx2";
  return "";
}

Result<tinygltf::Model> load_original(const Rig& rig, const std::string& out_name) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_encoded_image, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  if (rig.source_path.empty()) {
    auto bytes = export_glb_bytes(rig, out_name);
    if (!bytes.ok()) return Error{bytes.error()};
    ok =
        loader.LoadBinaryFromMemory(&model, &err, &warn, bytes->data(), static_cast<unsigned>(bytes->size()));
  } else {
    std::ifstream f(rig.source_path, std::ios::binary);
    char magic[4] = {};
    if (!f.read(magic, 4)) return Error{rig.source_path + ": cannot read the original character file"};
    if (std::memcmp(magic, "glTF", 4) == 0)
      ok = loader.LoadBinaryFromFile(&model, &err, &warn, rig.source_path);
    else
      ok = loader.LoadASCIIFromFile(&model, &err, &warn, rig.source_path);
  }
  const std::string name = rig.source_path.empty() ? out_name : rig.source_path;
  if (!ok) return Error{name + ": cannot reload the original content: " + err};
  return model;
}

void pad4(std::vector<unsigned char>& data) {
  while (data.size() % 4) data.push_back(0);
}

// Merges every buffer into buffer 0 (no uri) and moves every image into a bufferView of it.
Status gather_into_one_buffer(tinygltf::Model& model, const std::string& name) {
  std::vector<unsigned char> data;
  std::vector<size_t> offset(model.buffers.size());
  for (size_t b = 0; b < model.buffers.size(); ++b) {
    pad4(data);
    offset[b] = data.size();
    data.insert(data.end(), model.buffers[b].data.begin(), model.buffers[b].data.end());
  }
  for (tinygltf::BufferView& v : model.bufferViews) {
    if (v.buffer < 0 || v.buffer >= static_cast<int>(model.buffers.size()))
      return Error{name + ": a bufferView names buffer " + std::to_string(v.buffer) +
                   ", which does not exist"};
    v.byteOffset += offset[v.buffer];
    v.buffer = 0;
  }
  for (size_t i = 0; i < model.images.size(); ++i) {
    tinygltf::Image& img = model.images[i];
    if (img.bufferView < 0) {
      if (img.image.empty())
        return Error{name + ": images/" + std::to_string(i) + ": its data could not be read (uri " + img.uri +
                     ")"};
      pad4(data);
      tinygltf::BufferView v;
      v.buffer = 0;
      v.byteOffset = data.size();
      v.byteLength = img.image.size();
      data.insert(data.end(), img.image.begin(), img.image.end());
      img.bufferView = static_cast<int>(model.bufferViews.size());
      model.bufferViews.push_back(v);
      if (img.mimeType.empty()) img.mimeType = sniff_mime(img.image);
      if (img.mimeType.empty()) img.mimeType = "image/png";
    }
    img.uri.clear();
    img.image.clear();
    img.as_is = false;
  }
  tinygltf::Buffer one;
  one.data = std::move(data);
  if (!model.buffers.empty()) {
    one.name = model.buffers[0].name;
    one.extras = model.buffers[0].extras;
  }
  model.buffers.assign(1, std::move(one));
  return {};
}

// Appends raw floats as one bufferView + accessor; returns the accessor index.
int add_float_accessor(tinygltf::Model& model, const std::vector<float>& values, int type, int count,
                       bool min_max) {
  std::vector<unsigned char>& data = model.buffers[0].data;
  pad4(data);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = data.size();
  v.byteLength = values.size() * sizeof(float);
  const auto* raw = reinterpret_cast<const unsigned char*>(values.data());
  data.insert(data.end(), raw, raw + v.byteLength);
  model.bufferViews.push_back(v);
  tinygltf::Accessor a;
  a.bufferView = static_cast<int>(model.bufferViews.size()) - 1;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = type;
  a.count = count;
  if (min_max) {
    const int n = static_cast<int>(values.size()) / count;
    a.minValues.assign(n, INFINITY);
    a.maxValues.assign(n, -INFINITY);
    for (int k = 0; k < count; ++k)
      for (int c = 0; c < n; ++c) {
        a.minValues[c] = std::min<double>(a.minValues[c], values[k * n + c]);
        a.maxValues[c] = std::max<double>(a.maxValues[c], values[k * n + c]);
      }
  }
  model.accessors.push_back(a);
  return static_cast<int>(model.accessors.size()) - 1;
}

// Greedy linear-segment fit: indices of the keys to keep so that interpolating between kept keys stays
// within `within(i0, i1, k)` for every dropped key k in (i0, i1). Keeps the first and last key.
template <class Within>
std::vector<int> reduce_keys(int n, Within within) {
  std::vector<int> kept;
  if (n == 0) return kept;
  kept.push_back(0);
  int start = 0;
  while (start < n - 1) {
    int end = start + 1;
    while (end + 1 < n) {
      bool ok = true;
      for (int k = start + 1; k <= end && ok; ++k) ok = within(start, end + 1, k);
      if (!ok) break;
      ++end;
    }
    kept.push_back(end);
    start = end;
  }
  return kept;
}

// Node rotation from skeleton-local rotation: undo the non-joint nodes folded between the parent joint and
// this joint (identity when there are none).
std::vector<Eigen::Quaterniond> fold_rotations(const tinygltf::Model& model, const Skeleton& skel) {
  std::vector<int> parent(model.nodes.size(), -1);
  for (size_t n = 0; n < model.nodes.size(); ++n)
    for (int c : model.nodes[n].children)
      if (c >= 0 && c < static_cast<int>(parent.size())) parent[c] = static_cast<int>(n);
  auto node_rotation = [&](int n) {
    const tinygltf::Node& node = model.nodes[n];
    if (node.matrix.size() == 16) {
      Eigen::Matrix4d m;
      for (int i = 0; i < 16; ++i) m(i % 4, i / 4) = node.matrix[i];
      return decompose(m).rotation;
    }
    if (node.rotation.size() == 4)
      return Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2])
          .normalized();
    return Eigen::Quaterniond::Identity();
  };
  std::vector<Eigen::Quaterniond> fold(skel.joint_count(), Eigen::Quaterniond::Identity());
  for (int j = 0; j < skel.joint_count(); ++j) {
    const int p = skel.parents[j];
    if (p < 0) continue;
    const int target = skel.gltf_nodes[p];
    std::vector<int> between;
    int n = parent[skel.gltf_nodes[j]];
    for (int guard = 0; n >= 0 && n != target && guard < static_cast<int>(model.nodes.size()); ++guard) {
      between.push_back(n);
      n = parent[n];
    }
    if (n != target) continue;
    Eigen::Quaterniond f = Eigen::Quaterniond::Identity();
    for (auto it = between.rbegin(); it != between.rend(); ++it) f = f * node_rotation(*it);
    fold[j] = f;
  }
  return fold;
}

// Animated nodes must use TRS, not a matrix (glTF 2.0 §5.25).
void matrix_to_trs(tinygltf::Node& node) {
  if (node.matrix.size() != 16) return;
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) m(i % 4, i / 4) = node.matrix[i];
  const Trs t = decompose(m);
  node.matrix.clear();
  node.translation = {t.translation.x(), t.translation.y(), t.translation.z()};
  node.rotation = {t.rotation.x(), t.rotation.y(), t.rotation.z(), t.rotation.w()};
  node.scale = {t.scale.x(), t.scale.y(), t.scale.z()};
}

}  // namespace

Result<AnimationExportReport> export_gltf_with_takes(const Rig& rig, const std::vector<Take>& takes,
                                                     const std::string& out_path,
                                                     const AnimationExportOptions& options) {
  const std::string out_name = std::filesystem::path(out_path).filename().string();
  const std::string ext = lower_extension(out_path);
  if (ext != ".glb" && ext != ".gltf") return Error{out_name + ": the output must end in .glb or .gltf"};
  const Skeleton& skel = rig.skeleton;
  const int joints = skel.joint_count();
  const std::vector<int> roots = skel.roots();
  for (const Take& t : takes) {
    for (size_t k = 0; k < t.keys.size(); ++k) {
      const TakeKey& key = t.keys[k];
      if (static_cast<int>(key.rotations.size()) != joints || key.root_translations.size() != roots.size())
        return Error{out_name + ": take '" + t.name + "' key " + std::to_string(k) + ": " +
                     std::to_string(key.rotations.size()) + " rotations and " +
                     std::to_string(key.root_translations.size()) + " root translations, the skeleton has " +
                     std::to_string(joints) + " joints and " + std::to_string(roots.size()) + " roots"};
      if (k > 0 && !(key.time > t.keys[k - 1].time))
        return Error{out_name + ": take '" + t.name + "' key " + std::to_string(k) +
                     ": time does not increase"};
    }
  }

  auto loaded = load_original(rig, out_name);
  if (!loaded.ok()) return Error{loaded.error()};
  tinygltf::Model model = std::move(loaded.value());
  for (int j = 0; j < joints; ++j)
    if (skel.gltf_nodes[j] < 0 || skel.gltf_nodes[j] >= static_cast<int>(model.nodes.size()))
      return Error{out_name + ": joint " + skel.names[j] + " names node " +
                   std::to_string(skel.gltf_nodes[j]) + ", which the original file does not have"};
  if (Status s = gather_into_one_buffer(model, out_name); !s) return Error{s.error()};
  const std::vector<Eigen::Quaterniond> fold = fold_rotations(model, skel);
  for (int j = 0; j < joints; ++j) matrix_to_trs(model.nodes[skel.gltf_nodes[j]]);

  AnimationExportReport report;
  report.original_animations = static_cast<int>(model.animations.size());
  std::set<std::string> used;
  for (const tinygltf::Animation& a : model.animations) used.insert(a.name);
  const double tol_rad = options.reduction_tolerance_degrees * std::numbers::pi / 180.0;
  const double tol_pos = options.reduction_translation_fraction * bind_diagonal(skel);
  const bool reduce = options.reduction_tolerance_degrees > 0;

  for (const Take& take : takes) {
    if (take.keys.empty()) continue;
    std::string name = take.name.empty() ? "take" : take.name;
    for (int n = 2; used.count(name); ++n)
      name = (take.name.empty() ? "take" : take.name) + " " + std::to_string(n);
    used.insert(name);
    report.animation_names.push_back(name);

    // Times as floats must stay strictly increasing: drop keys that collapse onto the previous one.
    std::vector<int> source;  // key indices written
    std::vector<float> all_times;
    for (size_t k = 0; k < take.keys.size(); ++k) {
      const float t = static_cast<float>(take.keys[k].time);
      if (!all_times.empty() && !(t > all_times.back())) continue;
      all_times.push_back(t);
      source.push_back(static_cast<int>(k));
    }
    const int n = static_cast<int>(source.size());

    tinygltf::Animation anim;
    anim.name = name;
    std::map<std::vector<int>, int> time_accessors;  // kept key set -> input accessor
    auto input_for = [&](const std::vector<int>& kept) {
      auto it = time_accessors.find(kept);
      if (it != time_accessors.end()) return it->second;
      std::vector<float> t;
      for (int i : kept) t.push_back(all_times[i]);
      const int a = add_float_accessor(model, t, TINYGLTF_TYPE_SCALAR, static_cast<int>(t.size()), true);
      time_accessors[kept] = a;
      return a;
    };
    auto add_channel = [&](int node, const char* path, const std::vector<int>& kept,
                           std::vector<float> values, int type) {
      tinygltf::AnimationSampler s;
      s.input = input_for(kept);
      s.output = add_float_accessor(model, values, type, static_cast<int>(kept.size()), false);
      s.interpolation = "LINEAR";
      anim.samplers.push_back(s);
      tinygltf::AnimationChannel c;
      c.sampler = static_cast<int>(anim.samplers.size()) - 1;
      c.target_node = node;
      c.target_path = path;
      anim.channels.push_back(c);
      report.keys_recorded += n;
      report.keys_written += static_cast<long long>(kept.size());
    };

    std::vector<int> every(n);
    for (int i = 0; i < n; ++i) every[i] = i;
    std::vector<Eigen::Quaterniond> q(n);
    for (int j = 0; j < joints; ++j) {
      const Eigen::Quaterniond undo = fold[j].conjugate();
      for (int i = 0; i < n; ++i) {
        q[i] = (undo * take.keys[source[i]].rotations[j]).normalized();
        if (i > 0) q[i] = quat_align(q[i], q[i - 1]);
      }
      std::vector<int> kept = every;
      if (reduce) {
        auto within = [&](int a, int b, int k) {
          const double u = (all_times[k] - all_times[a]) / static_cast<double>(all_times[b] - all_times[a]);
          return quat_angle(q[a].slerp(u, q[b]), q[k]) <= tol_rad;
        };
        kept = reduce_keys(n, within);
        for (size_t s = 0; s + 1 < kept.size(); ++s)
          for (int k = kept[s] + 1; k < kept[s + 1]; ++k) {
            const double u = (all_times[k] - all_times[kept[s]]) /
                             static_cast<double>(all_times[kept[s + 1]] - all_times[kept[s]]);
            report.max_rotation_error_degrees =
                std::max(report.max_rotation_error_degrees,
                         quat_angle(q[kept[s]].slerp(u, q[kept[s + 1]]), q[k]) * 180.0 / std::numbers::pi);
          }
      }
      std::vector<float> values;
      values.reserve(kept.size() * 4);
      for (int i : kept)
        for (double c : {q[i].x(), q[i].y(), q[i].z(), q[i].w()}) values.push_back(static_cast<float>(c));
      add_channel(skel.gltf_nodes[j], "rotation", kept, std::move(values), TINYGLTF_TYPE_VEC4);
    }
    for (size_t r = 0; r < roots.size(); ++r) {
      auto pos = [&](int i) { return take.keys[source[i]].root_translations[r]; };
      std::vector<int> kept = every;
      if (reduce) {
        auto within = [&](int a, int b, int k) {
          const double u = (all_times[k] - all_times[a]) / static_cast<double>(all_times[b] - all_times[a]);
          return ((1 - u) * pos(a) + u * pos(b) - pos(k)).norm() <= tol_pos;
        };
        kept = reduce_keys(n, within);
      }
      std::vector<float> values;
      for (int i : kept)
        for (int c = 0; c < 3; ++c) values.push_back(static_cast<float>(pos(i)[c]));
      add_channel(skel.gltf_nodes[roots[r]], "translation", kept, std::move(values), TINYGLTF_TYPE_VEC3);
    }
    model.animations.push_back(std::move(anim));
  }
  model.buffers[0].uri.clear();
  model.asset.generator = options.generator;

  tinygltf::TinyGLTF writer;
  std::ostringstream out;
  if (!writer.WriteGltfSceneToStream(&model, out, ext == ".gltf", ext == ".glb"))
    return Error{out_name + ": tinygltf could not serialise the model"};
  const std::string bytes = out.str();
  const std::string tmp = out_path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return Error{out_path + ": cannot create the file"};
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!f) return Error{out_path + ": write failed"};
  }
  std::error_code ec;
  std::filesystem::rename(tmp, out_path, ec);
  if (ec) return Error{out_path + ": cannot move the written file into place: " + ec.message()};
  return report;
}

}  // namespace tangible::io
