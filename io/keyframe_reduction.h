// reduce_keys: the greedy linear-segment fit every animation export uses to drop keys
// (io/gltf_animation_export, io/vrm_animation_export): the indices of the keys to keep, so that interpolating
// between kept keys stays within tolerance for every dropped key.
#pragma once

#include <vector>

namespace tangible::io {

// Inputs:  n       number of keys of one channel (0..)
//          within  within(i0, i1, k): true when interpolating keys i0 and i1 at key k's time is within
//                  tolerance of key k (i0 < k < i1)
//          max_span  0: segments of any length; > 0: no kept key is more than max_span keys after the
//                    previous one (bounds the work at n x max_span checks per channel)
// Output:  increasing key indices; the first and the last key are always kept (empty for n = 0).
template <class Within>
std::vector<int> reduce_keys(int n, Within within, int max_span = 0) {
  std::vector<int> kept;
  if (n == 0) return kept;
  kept.push_back(0);
  int start = 0;
  while (start < n - 1) {
    int end = start + 1;
    while (end + 1 < n && (max_span <= 0 || end + 1 - start <= max_span)) {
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

}  // namespace tangible::io
