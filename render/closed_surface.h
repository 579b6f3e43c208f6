// closed_surface: which triangles may be back-face culled without any visible change.
//
// Vertices are welded by exact position (UV, normal and material seams join rather than cut) and triangles
// grouped into pieces joined across manifold edges (one triangle each way), so each piece is consistently
// wound. A piece in which every edge is run as often one way as the other is a closed surface (pinched
// edges, where decimation left four triangles on one edge, included): seen from outside it, only the faces
// turned towards the eye can show, so culling the others removes nothing. Open sheets, holes and
// inconsistent winding make the piece kOpen, drawn two-sided as before. This is stricter than glTF's
// doubleSided=false (which allows culling any surface) and never culls a face that could show from outside.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace tangible::render {

enum class SurfaceClosure : uint8_t {
  kOpen,     // do not cull
  kOutward,  // closed, counter-clockwise faces point out of the enclosed volume: cull GL_BACK
  kInward,   // closed, wound the other way round (negative volume): cull GL_FRONT
};

// `positions`: #V x 3 (any frame). `indices`: triangle list, 3 per triangle. Returns one value per triangle:
// the closure of the piece it belongs to. Any index >= #V makes every triangle kOpen; so do triangles of zero
// area after welding (they draw nothing anyway) and pieces enclosing no volume.
std::vector<SurfaceClosure> triangle_closure(const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& positions,
                                             const std::vector<uint32_t>& indices);

}  // namespace tangible::render
