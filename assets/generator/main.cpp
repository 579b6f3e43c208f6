// tangible_generate: writes the bundled demo creatures as .glb files.
//   tangible_generate OUT_DIR [dragon|scorpion|horse|dancer ...]   (all four when none is named)
// Deterministic: the same build writes the same bytes.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "creature.h"
#include "creature_rig.h"
#include "io/gltf_export.h"

int main(int argc, char** argv) {
  using namespace tangible;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR [dragon|scorpion|horse|dancer ...]\n", argv[0]);
    return 2;
  }
  const std::filesystem::path out_dir = argv[1];
  std::vector<std::string> wanted(argv + 2, argv + argc);
  if (wanted.empty()) wanted = {"dragon", "scorpion", "horse", "dancer"};
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  for (const std::string& name : wanted) {
    gen::Creature c;
    if (name == "dragon") c = gen::make_dragon();
    else if (name == "scorpion") c = gen::make_scorpion();
    else if (name == "horse") c = gen::make_horse();
    else if (name == "dancer") c = gen::make_dancer();
    else {
      std::fprintf(stderr, "unknown creature '%s'\n", name.c_str());
      return 2;
    }
    gen::RigStats stats;
    const Rig rig = gen::creature_rig(c, &stats);
    io::ExportOptions options;
    options.generator = "Tangible tangible_generate";
    options.copyright = "Tangible demo creature, generated; CC0";
    const std::string path = (out_dir / (name + ".glb")).string();
    if (Status s = io::export_gltf(rig, path, options); !s) {
      std::fprintf(stderr, "%s\n", s.error().c_str());
      return 1;
    }
    std::printf("%s: %d joints, %d triangles (%d body from %d, %d membrane), %d vertices, %zu parts, %zu clips, volume %.3f m3\n",
                path.c_str(), rig.skeleton.joint_count(), rig.mesh.triangle_count(), stats.body_triangles, stats.meshed_triangles,
                stats.membrane_triangles, rig.mesh.vertex_count(), rig.mesh.parts.size(), rig.clips.size(),
                stats.signed_volume);
  }
  return 0;
}
