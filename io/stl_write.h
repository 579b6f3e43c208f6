// stl_write: a closed triangle mesh as a binary STL file (the format every slicer reads), in millimetres.
// Layout (little-endian): 80-byte header, uint32 triangle count, then per triangle the unit face normal and
// three vertices (12 float32) and a uint16 attribute (0). Vertices are written counter-clockwise seen from
// outside, as STL asks; the normal is recomputed from them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/common/result.h"

namespace tangible::io {

// `positions`: #V vertices, mm. `indices`: 3 per triangle into `positions`. `header`: up to 80 characters of
// text (longer is cut; it must not start with "solid", which readers take for ASCII STL: it is then
// prefixed). Errors name the file: an index out of range, or the file cannot be opened or written.
Status write_stl(const std::string& path, const std::vector<Eigen::Vector3f>& positions,
                 const std::vector<uint32_t>& indices, const std::string& header = "");

}  // namespace tangible::io
