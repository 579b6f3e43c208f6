#include "core/reduction/local_search.h"

namespace tangible {

int tree_distance(const Skeleton& sk, int a, int b) {
  auto depth = [&](int j) {
    int d = 0;
    while (sk.parents[j] >= 0) j = sk.parents[j], ++d;
    return d;
  };
  int da = depth(a), db = depth(b), dist = 0;
  while (da > db) a = sk.parents[a], --da, ++dist;
  while (db > da) b = sk.parents[b], --db, ++dist;
  while (a != b) {
    if (sk.parents[a] < 0 || sk.parents[b] < 0) return -1;
    a = sk.parents[a];
    b = sk.parents[b];
    dist += 2;
  }
  return dist;
}

LocalSearchResult local_search(const DeviceObjective& objective, const std::vector<uint8_t>& driven,
                               const std::vector<uint8_t>& candidates, int radius, int max_moves) {
  LocalSearchResult out;
  out.driven = driven;
  out.error_before = objective.total(driven);
  double current = out.error_before;
  const int n = static_cast<int>(driven.size());
  const Skeleton& sk = *objective.skeleton;
  while (out.moves < max_moves && !objective.cancelled()) {
    std::vector<std::pair<int, int>> moves;
    std::vector<std::vector<uint8_t>> sets;
    for (int from = 0; from < n; ++from) {
      if (!out.driven[from]) continue;
      for (int to = 0; to < n; ++to) {
        if (out.driven[to] || !candidates[to]) continue;
        const int d = tree_distance(sk, from, to);
        if (d < 0 || (radius > 0 && d > radius)) continue;
        moves.push_back({from, to});
        sets.push_back(out.driven);
        sets.back()[from] = 0;
        sets.back()[to] = 1;
      }
    }
    if (moves.empty()) break;
    const std::vector<double> e = objective.totals(sets);
    out.evaluations += static_cast<int>(e.size());
    int best = 0;
    for (int i = 1; i < static_cast<int>(e.size()); ++i)
      if (e[i] < e[best]) best = i;
    if (!(e[best] < current * (1.0 - 1e-9))) break;
    out.driven = sets[best];
    current = e[best];
    ++out.moves;
  }
  out.error_after = current;
  return out;
}

}  // namespace tangible
