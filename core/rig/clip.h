// Clip: an animation as plain data (glTF's animation, resolved to joints).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace tangible {

enum class Interpolation { kLinear, kStep, kCubicSpline };
enum class TrackPath { kTranslation, kRotation, kScale };

struct Track {
  int joint = -1;  // joint index in the Skeleton
  TrackPath path = TrackPath::kRotation;
  Interpolation interpolation = Interpolation::kLinear;
  std::vector<double> times;  // #K strictly increasing key times, seconds
  // Values: #K (LINEAR, STEP) or 3 #K (CUBICSPLINE: in-tangent, value, out-tangent per key).
  // Translation and scale use xyz; rotations are quaternions stored as (x, y, z, w) like glTF.
  std::vector<Eigen::Vector4d> values;
};

// A clip's morph-weight animation of one MorphGroup (glTF channel path "weights").
struct WeightTrack {
  int group = -1;  // into SkinnedMesh::morphs
  Interpolation interpolation = Interpolation::kLinear;
  std::vector<double> times;  // #K strictly increasing key times, seconds
  // #K * #T values key-major (LINEAR, STEP), or 3 * #K * #T (CUBICSPLINE: in-tangents, values, out-tangents
  // of a key, each #T long, as in glTF's output accessor); #T = the group's target count.
  std::vector<float> values;
};

struct Clip {
  std::string name;             // unique within a rig; unnamed clips get "clip<N>"
  std::vector<Track> tracks;
  std::vector<WeightTrack> weight_tracks;  // empty when the clip animates no blend shape
  std::vector<double> key_times;  // sorted distinct key times over all tracks, seconds
  double duration = 0.0;          // largest key time, seconds (clips play from t = 0)
};

}  // namespace tangible
