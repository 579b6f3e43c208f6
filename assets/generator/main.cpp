// tangible_generate: writes the bundled demo creatures as .glb files.
//   tangible_generate OUT_DIR [dragon|scorpion|horse|dancer|face|dancer_vrm1|dancer_vrm0 ...]   (all when
//     none is named); dancer_vrm1 / dancer_vrm0 are the VRM test avatars (vrm_avatar.h), written as .vrm
//   tangible_generate --preview-morphs OUT_DIR [face ...]: also writes NAME_<k>.glb per blend shape k, its
//     target baked into the mesh at weight 1 (for looking at a target with any viewer).
// Deterministic: the same build writes the same bytes. For a creature with blend shapes it also prints how
// well the proposed joint-to-weights mapping (core/device/morph_mapping.h) fits its clips' samples.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "creature.h"
#include "core/device/morph_mapping.h"
#include "core/rig/morphing.h"
#include "creature_rig.h"
#include "io/gltf_export.h"
#include "vrm_avatar.h"

int main(int argc, char** argv) {
  using namespace tangible;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR [dragon|scorpion|horse|dancer|face|dancer_vrm1|dancer_vrm0 ...]\n", argv[0]);
    return 2;
  }
  const bool preview = std::string(argv[1]) == "--preview-morphs";
  if (preview && argc < 3) {
    std::fprintf(stderr, "usage: %s --preview-morphs OUT_DIR [face ...]\n", argv[0]);
    return 2;
  }
  const std::filesystem::path out_dir = argv[preview ? 2 : 1];
  std::vector<std::string> wanted(argv + (preview ? 3 : 2), argv + argc);
  if (wanted.empty()) wanted = {"dragon", "scorpion", "horse", "dancer", "face", "dancer_vrm1", "dancer_vrm0"};
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  for (const std::string& name : wanted) {
    gen::Creature c;
    if (name == "dragon") c = gen::make_dragon();
    else if (name == "scorpion") c = gen::make_scorpion();
    else if (name == "horse") c = gen::make_horse();
    else if (name == "dancer") c = gen::make_dancer();
    else if (name == "face") c = gen::make_face();
    else if (name == "dancer_vrm1" || name == "dancer_vrm0") c = gen::make_vrm_dancer();
    else {
      std::fprintf(stderr, "unknown creature '%s'\n", name.c_str());
      return 2;
    }
    gen::RigStats stats;
    const Rig rig = gen::creature_rig(c, &stats);
    io::ExportOptions options;
    options.generator = "Tangible tangible_generate";
    options.copyright = "Tangible demo creature, generated; CC0";
    const bool vrm = name == "dancer_vrm1" || name == "dancer_vrm0";
    const std::string path = (out_dir / (name + (vrm ? ".vrm" : ".glb"))).string();
    if (Status s = vrm ? gen::write_vrm_avatar(rig, name == "dancer_vrm0", path, options) : io::export_gltf(rig, path, options); !s) {
      std::fprintf(stderr, "%s\n", s.error().c_str());
      return 1;
    }
    std::printf("%s: %d joints, %d triangles (%d body from %d, %d membrane), %d vertices, %zu parts, %zu clips, volume %.3f m3\n",
                path.c_str(), rig.skeleton.joint_count(), rig.mesh.triangle_count(), stats.body_triangles, stats.meshed_triangles,
                stats.membrane_triangles, rig.mesh.vertex_count(), rig.mesh.parts.size(), rig.clips.size(),
                stats.signed_volume);
    if (rig.mesh.morph_channel_count() > 0 && !rig.clips.empty()) {
      // The proposal a user gets for the head (or else the root): its RMS weight error over the samples.
      int joint = rig.skeleton.find_name("head");
      if (joint < 0) joint = 0;
      auto fit = propose_morph_mapping(rig, MorphSource{MorphSourceKind::kPoseJoint, joint},
                                       morph_fit_joint_of_skeleton(rig.skeleton, joint));
      if (!fit) {
        std::fprintf(stderr, "%s: %s\n", path.c_str(), fit.error().c_str());
        return 1;
      }
      for (int k = 0; preview && k < rig.mesh.morph_channel_count(); ++k) {
        Rig baked = rig;
        std::vector<float> weights(rig.mesh.morph_channel_count(), 0.0f);
        weights[k] = 1.0f;
        VertexRows3f positions, normals;
        morph_bind_vertices(rig.mesh, weights, positions, &normals);
        baked.mesh.positions = positions;
        baked.mesh.normals = normals;
        baked.mesh.morphs.clear();
        for (Clip& clip : baked.clips) clip.weight_tracks.clear();
        const std::string baked_path = (out_dir / (name + "_" + std::to_string(k) + ".glb")).string();
        if (Status s = io::export_gltf(baked, baked_path, options); !s) {
          std::fprintf(stderr, "%s\n", s.error().c_str());
          return 1;
        }
      }
      std::printf("%s: %d blend shapes; mapping proposal from joint %s: %zu rows, RMS weight error %.3g (max %.3g) over %d samples\n",
                  path.c_str(), rig.mesh.morph_channel_count(), rig.skeleton.names[joint].c_str(), fit->mapping.rows.size(),
                  fit->rms, fit->max_error, fit->sample_count);
      const double degree = 180.0 / 3.14159265358979323846;
      for (const MorphMappingRow& r : fit->mapping.rows)
        std::printf("  %-12s <- %-7s weight 0 at %7.2f deg, 1 at %7.2f deg\n",
                    rig.mesh.morphs[0].targets[r.channel].name.c_str(), morph_angle_name(r.angle),
                    r.angle_zero * degree, r.angle_one * degree);
    }
  }
  return 0;
}
