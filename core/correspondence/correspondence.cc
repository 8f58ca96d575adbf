#include "core/correspondence/correspondence.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace trisense::core {

namespace {

struct Traversal {
  Crossing enter, leave;
};

std::vector<Traversal> Traversals(const std::vector<Crossing>& crossings) {
  std::vector<Traversal> out;
  for (size_t i = 0; i + 1 < crossings.size(); ++i) {
    const Crossing& a = crossings[i];
    if (!a.entering) continue;
    for (size_t j = i + 1; j < crossings.size(); ++j) {
      if (crossings[j].plate != a.plate) continue;
      if (!crossings[j].entering) out.push_back({a, crossings[j]});
      break;
    }
  }
  return out;
}

}  // namespace

CorrespondenceResult MatchEvents(const std::vector<PlateBar>& bars,
                                 const std::vector<Crossing>& crossings,
                                 const std::vector<Eigen::Vector3d>& g, double metres_per_unit,
                                 const CorrespondenceOptions& o) {
  CorrespondenceResult result;
  const std::vector<Traversal> t = Traversals(crossings);
  const int n = static_cast<int>(t.size()), m = static_cast<int>(bars.size());
  result.bars = m;
  result.traversals = n;
  if (n == 0 || m == 0) return result;
  const auto length = [&](const Crossing& a, const Crossing& b) {
    return metres_per_unit * TrackLength(g, a.k, a.fraction, b.k, b.fraction);
  };
  const auto pair_cost = [&](int i, int j) {
    const double camera = length(t[i].enter, t[i].leave);
    return std::abs(bars[j].length_m() - camera) / bars[j].length_m();
  };
  const auto step_cost = [&](int i0, int j0, int i, int j) {
    const double camera = length(t[i0].enter, t[i].enter);
    const double wheel = bars[j].start_m - bars[j0].start_m;
    const double error = std::abs(wheel - camera) / wheel;
    return wheel > 0 && error <= o.max_step_error ? error : std::numeric_limits<double>::infinity();
  };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> best(n, std::vector<double>(m, inf));
  std::vector<std::vector<std::pair<int, int>>> from(n,
                                                     std::vector<std::pair<int, int>>(m, {-1, -1}));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const double c = pair_cost(i, j);
      if (c > o.max_length_error) continue;
      // Start the alignment here, skipping everything before.
      double b = c + o.skip_cost * (i + j);
      std::pair<int, int> f = {-1, -1};
      for (int i0 = 0; i0 < i; ++i0) {
        for (int j0 = 0; j0 < j; ++j0) {
          if (best[i0][j0] == inf) continue;
          const double cand = best[i0][j0] + c + step_cost(i0, j0, i, j) +
                              o.skip_cost * ((i - i0 - 1) + (j - j0 - 1));
          if (cand < b) {
            b = cand;
            f = {i0, j0};
          }
        }
      }
      best[i][j] = b;
      from[i][j] = f;
    }
  }
  double total = inf;
  std::pair<int, int> end = {-1, -1};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      if (best[i][j] == inf) continue;
      const double c = best[i][j] + o.skip_cost * ((n - 1 - i) + (m - 1 - j));
      if (c < total) {
        total = c;
        end = {i, j};
      }
    }
  }
  std::vector<std::pair<int, int>> pairs;
  for (std::pair<int, int> at = end; at.first >= 0; at = from[at.first][at.second])
    pairs.push_back(at);
  std::reverse(pairs.begin(), pairs.end());
  for (const auto& [i, j] : pairs) {
    result.tssms.push_back({0, t[i].enter, bars[j].start_scan, bars[j].start_m});
    result.tssms.push_back({0, t[i].leave, bars[j].end_scan, bars[j].end_m});
  }
  for (size_t p = 0; p < result.tssms.size(); ++p) result.tssms[p].p = static_cast<int>(p) + 1;
  result.matched = static_cast<int>(pairs.size());
  return result;
}

}  // namespace trisense::core
