// import_gltf: the staged importer. container + JSON checks (gltf_document) -> skeleton (gltf_skeleton; the
// morph-mode skeleton for a file with morph targets and no skin) -> meshes, blend shapes and deforming joints
// (gltf_mesh) -> clips and weight tracks (gltf_clips) -> sample poses with their weights (core/sample_poses).
#include "io/gltf_import.h"

#include "core/humanoid/humanoid_recognition.h"
#include "core/rig/sample_poses.h"
#include "io/gltf_clips.h"
#include "io/gltf_document.h"
#include "io/gltf_mesh.h"
#include "io/gltf_skeleton.h"
#include "io/gltf_validate.h"
#include "io/vrm_expressions.h"
#include "io/vrm_humanoid.h"

namespace tangible::io {

namespace {

Result<Rig> import_document(const GltfDocument& doc, const std::string& path, const ImportOptions& options) {
  if (Status st = validate_gltf_contents(doc); !st) return Error{st.error()};
  Rig rig;
  rig.source_path = path;
  GltfRigFrames frames;
  if (Status st = import_gltf_skeleton(doc, rig, frames); !st) return Error{st.error()};
  // The humanoid map: a VRM file's own (a malformed one is a note, the file still opens), else the bone
  // names checked by topology (core/humanoid/humanoid_recognition).
  if (auto vrm = read_vrm_humanoid(doc.json, rig.skeleton, doc.filename); vrm) {
    rig.humanoid = vrm->map;
    rig.report.notes.insert(rig.report.notes.end(), vrm->notes.begin(), vrm->notes.end());
  } else {
    rig.report.notes.push_back(vrm.error() + "; the VRM humanoid map is not used");
  }
  if (!rig.humanoid.is_humanoid()) rig.humanoid = recognize_humanoid(rig.skeleton);
  if (Status st = import_gltf_meshes(doc, frames, options, rig); !st) return Error{st.error()};
  // VRM expressions: a blend shape that is the whole of one expression is named after it (for the mapping).
  if (auto expressions = read_vrm_expressions(doc.json, rig.mesh.morphs, doc.filename); !expressions) {
    rig.report.notes.push_back(expressions.error() + "; the VRM expressions are not used");
  } else if (!expressions->empty()) {
    const int named = name_vrm_expression_targets(*expressions, rig.mesh.morphs);
    std::string names;
    for (const VrmExpression& e : *expressions) names += (names.empty() ? "" : ", ") + e.name;
    rig.report.notes.push_back("VRM expressions: " + std::to_string(expressions->size()) + " (" + names + "); " +
                               std::to_string(named) + " are a blend shape of their own and name it");
  }
  if (Status st = import_gltf_clips(doc, frames, rig); !st) return Error{st.error()};
  if (const GltfCompressionSummary& c = doc.compression; c.any()) {
    std::string what;
    if (c.draco_primitives)
      what = "KHR_draco_mesh_compression (" + std::to_string(c.draco_primitives) + " primitive(s))";
    if (c.meshopt_views)
      what += (what.empty() ? "" : " and ") + std::string("EXT_meshopt_compression (") +
              std::to_string(c.meshopt_views) + " bufferView(s))";
    rig.report.notes.push_back("compressed with " + what + ": " + std::to_string(c.compressed_bytes) +
                               " bytes decoded to " + std::to_string(c.decoded_bytes));
    rig.report.notes.insert(rig.report.notes.end(), c.notes.begin(), c.notes.end());
  }
  // The size unit of the duplicate test: the joints' bind diagonal, or the mesh's when all joints coincide.
  double size = frames.bind_diagonal;
  if (!(size > 1e-9) && rig.mesh.vertex_count() > 0)
    size = (rig.mesh.positions.colwise().maxCoeff() - rig.mesh.positions.colwise().minCoeff())
               .cast<double>()
               .norm();
  if (!(size > 1e-9)) size = 1.0;
  DuplicateThresholds thresholds;
  thresholds.rotation = options.duplicate_rotation;
  thresholds.translation = options.duplicate_translation * size;
  rig.samples =
      sample_poses(rig.skeleton, rig.clips, thresholds, &rig.report.dropped_duplicate_poses, rig.mesh.morphs);
  return rig;
}

}  // namespace

Result<Rig> import_gltf(const std::string& path, const ImportOptions& options) {
  auto doc = load_gltf_document(path);
  if (!doc) return Error{doc.error()};
  return import_document(doc.value(), path, options);
}

Result<Rig> import_gltf_from_memory(const std::vector<unsigned char>& bytes, const std::string& filename,
                                    const ImportOptions& options) {
  auto doc = load_gltf_document_from_memory(bytes, filename, "");
  if (!doc) return Error{doc.error()};
  return import_document(doc.value(), filename, options);
}

}  // namespace tangible::io
