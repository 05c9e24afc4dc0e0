// Sample statistics shared by the tools, the benchmark and the plots.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace humanoid_mldof {
namespace common {

/// The p-quantile of a sample (p clamped to [0, 1]) by linear interpolation between order
/// statistics (numpy's default, R's type 7): the median of an even count is the mean of the two
/// middle values. An empty sample gives 0 (the tools print a summary even when nothing ran).
inline double quantile(std::vector<double> s, double p) {
  if (s.empty()) return 0.0;
  std::sort(s.begin(), s.end());
  const double pos = std::clamp(p, 0.0, 1.0) * static_cast<double>(s.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, s.size() - 1);
  return s[lo] + (pos - static_cast<double>(lo)) * (s[hi] - s[lo]);
}

/// quantile(s, 0.5).
inline double median(std::vector<double> s) { return quantile(std::move(s), 0.5); }

}  // namespace common
}  // namespace humanoid_mldof
