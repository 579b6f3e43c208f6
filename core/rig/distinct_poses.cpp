#include "core/rig/distinct_poses.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/rig/transform.h"

namespace tangible {

namespace {

constexpr int kDistinctFeaturesPerJoint = 15;
constexpr int kDistinctMaxDimensions = 4;      // at most 2^4 cells per query
constexpr int kDistinctPreselect = 24;          // features (largest spread) the greedy choice looks at
constexpr size_t kDistinctSampleSize = 256;     // kept poses the choice is made on
constexpr double kDistinctMaxCell = 1e12;       // |feature / cell| beyond this: outside the grid
constexpr double kDistinctSlack = 1.01;         // bounds are widened by 1 % (rounding)

// A usable half-width: finite and positive; anything else cannot size a grid cell.
double usable_or_inf(double b) { return std::isfinite(b) && b > 0 ? b : std::numeric_limits<double>::infinity(); }

uint64_t mix_cell(uint64_t h, int64_t v) {
  uint64_t x = h ^ (static_cast<uint64_t>(v) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2));
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

DistinctPoses::DistinctPoses(const DuplicateThresholds& thresholds) : thresholds_(thresholds) {
  // near_duplicate: |qa . qb| > m = cos(r / 2) on the normalised quaternions. With d = |qa . qb| and the
  // relative angle t (d = cos(t / 2)), ||Ra - Rb||_F^2 = 8 sin^2(t / 2) = 8 (1 - d)(1 + d) <= 16 (1 - d)
  // < 16 (1 - m): every matrix entry differs by less than 4 sqrt(1 - m); 1e-14 covers the rounding of m, of
  // the normalisation and of the dot product. A NaN threshold never rejects: no bound.
  const double m = std::cos(0.5 * thresholds.rotation);
  rotation_bound_ =
      std::isnan(m) ? std::numeric_limits<double>::infinity()
                    : usable_or_inf(kDistinctSlack * 4.0 * std::sqrt(std::max(0.0, 1.0 - m) + 1e-14) + 1e-12);
  // |ta - tb|^2 < translation^2: every component differs by less than |translation|.
  translation_bound_ = usable_or_inf(kDistinctSlack * std::abs(thresholds.translation));
  scale_bound_ = usable_or_inf(kDistinctSlack * thresholds.scale);
  weight_bound_ = usable_or_inf(kDistinctSlack * thresholds.weight);
}

double DistinctPoses::bound(int k) const {
  if (static_cast<size_t>(k) >= kDistinctFeaturesPerJoint * joints_) return weight_bound_;
  const int e = k % kDistinctFeaturesPerJoint;
  return e < 9 ? rotation_bound_ : e < 12 ? translation_bound_ : scale_bound_;
}

double DistinctPoses::feature(const Pose& pose, int k) const {
  if (static_cast<size_t>(k) >= kDistinctFeaturesPerJoint * joints_)
    return pose.weights[k - kDistinctFeaturesPerJoint * joints_];
  const Trs& t = pose.local[k / kDistinctFeaturesPerJoint];
  const int e = k % kDistinctFeaturesPerJoint;
  if (e >= 12) return t.scale[e - 12];
  if (e >= 9) return t.translation[e - 9];
  // The rotation matrix of the quaternion normalised as near_duplicate normalises it.
  const Eigen::Quaterniond q = t.rotation.normalized();
  const double x = q.x(), y = q.y(), z = q.z(), w = q.w();
  switch (e) {
    case 0: return 1 - 2 * (y * y + z * z);
    case 1: return 2 * (x * y - z * w);
    case 2: return 2 * (x * z + y * w);
    case 3: return 2 * (x * y + z * w);
    case 4: return 1 - 2 * (x * x + z * z);
    case 5: return 2 * (y * z - x * w);
    case 6: return 2 * (x * z - y * w);
    case 7: return 2 * (y * z + x * w);
    default: return 1 - 2 * (x * x + y * y);
  }
}

bool DistinctPoses::regular(const Pose& pose) const {
  if (!shape_set_ || pose.local.size() != joints_ || pose.weights.size() != weights_) return false;
  for (const Trs& t : pose.local)
    if (!usable_rotation(t.rotation) || !t.translation.allFinite() || !t.scale.allFinite()) return false;
  for (float w : pose.weights)
    if (!std::isfinite(w)) return false;
  return true;
}

bool DistinctPoses::cell_of(const Pose& pose, std::vector<int64_t>& cell) const {
  cell.resize(dims_.size());
  for (size_t d = 0; d < dims_.size(); ++d) {
    const double u = feature(pose, dims_[d]) * inverse_cell_[d];
    if (!(std::abs(u) < kDistinctMaxCell)) return false;
    cell[d] = static_cast<int64_t>(std::floor(u));
  }
  return true;
}

bool DistinctPoses::has_near_duplicate(const Pose& pose) const { return near_duplicate_kept(pose, regular(pose)); }

bool DistinctPoses::near_duplicate_kept(const Pose& pose, bool regular_pose) const {
  auto check = [&](int i) {
    ++comparisons_;
    return near_duplicate(kept_[i].pose, pose, thresholds_);
  };
  for (int i : outside_)
    if (check(i)) return true;
  if (in_grid_ == 0) return false;
  // Cells (width 2b, b the feature's bound) of u - 1/2 and u + 1/2 in cell units: a near-duplicate is
  // within b (<= 0.496 cells with the slack) of the pose along every grid feature.
  std::array<int64_t, kDistinctMaxDimensions> lo{}, hi{};
  bool placed = regular_pose;
  for (size_t d = 0; placed && d < dims_.size(); ++d) {
    const double u = feature(pose, dims_[d]) * inverse_cell_[d];
    if (!(std::abs(u) < kDistinctMaxCell)) placed = false;
    else {
      lo[d] = static_cast<int64_t>(std::floor(u - 0.5));
      hi[d] = static_cast<int64_t>(std::floor(u + 0.5));
    }
  }
  if (!placed) {  // a pose the grid cannot place: every kept pose
    for (const auto& [key, members] : grid_)
      for (int i : members)
        if (check(i)) return true;
    return false;
  }
  std::array<int64_t, kDistinctMaxDimensions> cell = lo;
  for (;;) {
    uint64_t h = 0;
    for (size_t d = 0; d < dims_.size(); ++d) h = mix_cell(h, cell[d]);
    if (auto it = grid_.find(h); it != grid_.end())
      for (int i : it->second)
        if (check(i)) return true;
    size_t d = 0;
    for (; d < dims_.size(); ++d) {
      if (cell[d] < hi[d]) {
        ++cell[d];
        break;
      }
      cell[d] = lo[d];
    }
    if (d == dims_.size()) break;
  }
  return false;
}

void DistinctPoses::insert_in_grid(int index, bool regular_pose) {
  std::vector<int64_t> cell;
  if (!regular_pose || !cell_of(kept_[index].pose, cell)) {
    outside_.push_back(index);
    return;
  }
  uint64_t h = 0;
  for (int64_t c : cell) h = mix_cell(h, c);
  grid_[h].push_back(index);
  ++in_grid_;
}

bool DistinctPoses::add(SamplePose sample) {
  bool regular_pose = regular(sample.pose);  // once per pose: it walks every joint
  if (near_duplicate_kept(sample.pose, regular_pose)) return false;
  if (!shape_set_) {
    shape_set_ = true;
    joints_ = sample.pose.local.size();
    weights_ = sample.pose.weights.size();
    regular_pose = regular(sample.pose);
  }
  kept_.push_back(std::move(sample));
  insert_in_grid(static_cast<int>(kept_.size()) - 1, regular_pose);
  if (in_grid_ >= next_rebuild_) {
    next_rebuild_ = 4 * in_grid_;
    rebuild();
  }
  return true;
}

void DistinctPoses::rebuild() {
  choose_dimensions();
  grid_.clear();
  outside_.clear();
  in_grid_ = 0;
  for (size_t i = 0; i < kept_.size(); ++i) insert_in_grid(static_cast<int>(i), regular(kept_[i].pose));
}

void DistinctPoses::choose_dimensions() {
  // The regular kept poses, an evenly strided sample of them.
  std::vector<int> pool;
  for (size_t i = 0; i < kept_.size(); ++i)
    if (regular(kept_[i].pose)) pool.push_back(static_cast<int>(i));
  std::vector<int> sample;
  const size_t n = std::min(pool.size(), kDistinctSampleSize);
  for (size_t s = 0; s < n; ++s) sample.push_back(pool[s * pool.size() / n]);
  // Each usable feature's values over the sample in units of its bound; keep those of largest spread.
  const int features = static_cast<int>(kDistinctFeaturesPerJoint * joints_ + weights_);
  std::vector<std::pair<double, int>> spread;
  for (int k = 0; k < features; ++k) {
    const double b = bound(k);
    if (!std::isfinite(b)) continue;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int i : sample) {
      const double v = feature(kept_[i].pose, k);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    const double s = (hi - lo) / b;
    if (s > 2.0 && std::isfinite(s)) spread.push_back({s, k});
  }
  std::sort(spread.begin(), spread.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  if (spread.size() > static_cast<size_t>(kDistinctPreselect)) spread.resize(kDistinctPreselect);
  std::vector<std::vector<double>> values(spread.size());  // values[c][s]: candidate c, sample s, bound units
  for (size_t c = 0; c < spread.size(); ++c)
    for (int i : sample) values[c].push_back(feature(kept_[i].pose, spread[c].second) / bound(spread[c].second));
  // Greedy: add the feature that leaves the fewest sample pairs within 2 bounds on all chosen features (pairs
  // that would share a query's cells), while it removes at least a tenth of them.
  const size_t pairs = n * (n - 1) / 2;
  std::vector<char> close(pairs, 1);
  size_t close_count = pairs;
  dims_.clear();
  inverse_cell_.clear();
  std::vector<char> used(spread.size(), 0);
  while (dims_.size() < static_cast<size_t>(kDistinctMaxDimensions) && close_count > n) {
    size_t best = spread.size(), best_count = close_count;
    for (size_t c = 0; c < spread.size(); ++c) {
      if (used[c]) continue;
      size_t count = 0, p = 0;
      for (size_t a = 0; a < n; ++a)
        for (size_t b = a + 1; b < n; ++b, ++p)
          count += close[p] && std::abs(values[c][a] - values[c][b]) < 2.0;
      if (count < best_count) best = c, best_count = count;
    }
    if (best == spread.size() || best_count > close_count - close_count / 10) break;
    used[best] = 1;
    size_t p = 0;
    for (size_t a = 0; a < n; ++a)
      for (size_t b = a + 1; b < n; ++b, ++p)
        close[p] = close[p] && std::abs(values[best][a] - values[best][b]) < 2.0;
    close_count = best_count;
    dims_.push_back(spread[best].second);
    inverse_cell_.push_back(1.0 / (2.0 * bound(spread[best].second)));
  }
}

std::vector<SamplePose> DistinctPoses::take() {
  std::vector<SamplePose> out = std::move(kept_);
  kept_.clear();
  grid_.clear();
  outside_.clear();
  dims_.clear();
  inverse_cell_.clear();
  in_grid_ = 0;
  next_rebuild_ = 32;
  shape_set_ = false;
  return out;
}

}  // namespace tangible
