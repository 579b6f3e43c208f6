// libFuzzer harness for the glTF importer: any bytes, as a .glb or a self-contained .gltf, must give a Rig
// or an error message, never a crash, a hang or a sanitizer report, and a rig that keeps the importer's
// promises (indices, joints, parents, blend shapes). See tests/fuzz/README.md.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/rig/morphing.h"
#include "io/gltf_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<unsigned char> bytes(data, data + size);
  tangible::io::ImportOptions options;
  auto rig = tangible::io::import_gltf_from_memory(bytes, "fuzz.glb", options);
  if (rig.ok()) {
    // Touch what the importer promises so that a broken invariant shows up as a crash here.
    const auto& mesh = rig->mesh;
    for (uint32_t i : mesh.indices)
      if (i >= static_cast<uint32_t>(mesh.vertex_count())) __builtin_trap();
    for (int v = 0; v < mesh.vertex_count(); ++v)
      for (int k = 0; k < tangible::kMaxInfluences; ++k)
        if (mesh.joints(v, k) >= rig->skeleton.joint_count()) __builtin_trap();
    for (int j = 0; j < rig->skeleton.joint_count(); ++j)
      if (rig->skeleton.parents[j] >= j) __builtin_trap();
    // Blend shapes: groups in ascending, non-overlapping vertex ranges; every target's deltas cover its
    // group; a default weight per target; weight tracks sized keys x targets; sample weights #M or none.
    int end = 0;
    for (const tangible::MorphGroup& g : mesh.morphs) {
      if (g.first_vertex < end || g.vertex_count <= 0 || g.first_vertex + g.vertex_count > mesh.vertex_count() ||
          g.targets.empty() || g.default_weights.size() != g.targets.size())
        __builtin_trap();
      end = g.first_vertex + g.vertex_count;
      for (const tangible::MorphTarget& t : g.targets)
        if (t.position_deltas.rows() != g.vertex_count ||
            (t.normal_deltas.rows() != 0 && t.normal_deltas.rows() != g.vertex_count))
          __builtin_trap();
    }
    const int channels = mesh.morph_channel_count();
    for (const tangible::Clip& c : rig->clips)
      for (const tangible::WeightTrack& w : c.weight_tracks) {
        if (w.group < 0 || w.group >= static_cast<int>(mesh.morphs.size()) || w.times.empty()) __builtin_trap();
        const size_t n = mesh.morphs[w.group].targets.size();
        const size_t per_key = w.interpolation == tangible::Interpolation::kCubicSpline ? 3 * n : n;
        if (w.values.size() != per_key * w.times.size()) __builtin_trap();
      }
    for (const tangible::SamplePose& p : rig->samples)
      if (!p.pose.weights.empty() && static_cast<int>(p.pose.weights.size()) != channels) __builtin_trap();
    // And the CPU reference runs on it (reads every delta: ASan sees a short one).
    tangible::VertexRows3f positions, normals;
    if (!rig->samples.empty())
      tangible::morph_bind_vertices(mesh, rig->samples.front().pose.weights, positions, &normals);
  } else if (rig.error().empty()) {
    __builtin_trap();
  }
  return 0;
}
