// The uneven alternating split of a move (walking/footsteps.h): the walker's rule and the
// planner's step estimate share it, so both count the same steps.
//
// The feet alternate over the sub-moves of one screw motion exp(f·ξ) (ξ = log of the move),
// the outer (leading) foot's sub-moves a share `outer` of the move, the inner foot's a share
// `inner`, starting and ending with the outer foot's when n is odd: ceil(n/2)·outer +
// floor(n/2)·inner = 1, n + 1 steps with the closing one. A sidestep's outer foot may land
// nominal + max_lateral from the support, its inner one only min_foot_separation: 0.08 m and
// 0.03 m of base motion where the equal alternating gait allows 0.03 m twice.
#pragma once

#include <cmath>

namespace humanoid_mldof {
namespace common {

/// The largest share f in [0, 1] of a move whose sub-move exp(f·ξ) `ok(f)` accepts, by bisection
/// (ok(0), the nominal stance, is taken as true; the accepted shares are assumed to be [0, f]:
/// a caller re-tests the shares it uses).
template <class Ok>
double largestShare(Ok&& ok) {
  if (ok(1.0)) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 40; ++k) {
    const double mid = 0.5 * (lo + hi);
    (ok(mid) ? lo : hi) = mid;
  }
  return lo;
}

struct UnevenSplit {
  int n = 0;  // sub-moves; 0: none takes fewer steps
  double outer = 0.0, inner = 0.0;
};

/// The fewest sub-moves n, n + 1 < steps, whose shares fit the feet's largest shares
/// (outer_max, inner_max: largestShare of each foot's landing), and those shares: both scaled
/// by the same factor (the landings keep the same share of their limits).
inline UnevenSplit unevenSplit(double outer_max, double inner_max, int steps) {
  UnevenSplit s;
  if (!(outer_max > 0.0) || !(inner_max > 0.0)) return s;
  for (int n = 2; n + 1 < steps; ++n) {
    const double total = ((n + 1) / 2) * outer_max + (n / 2) * inner_max;
    if (total < 1.0) continue;
    s.n = n;
    s.outer = outer_max / total;
    s.inner = inner_max / total;
    return s;
  }
  return s;
}

}  // namespace common
}  // namespace humanoid_mldof
