// The uneven alternating split of a move (walking/footsteps.h): the walker's rule and the
// planner's step estimate share it, so both count the same steps.
//
// The feet alternate over the sub-moves of one screw motion exp(f·ξ) (ξ = log of the move),
// the outer (leading) foot's sub-moves a share `outer` of the move, the inner foot's a share
// `inner`, starting and ending with the outer foot's when n is odd: ceil(n/2)·outer +
// floor(n/2)·inner = 1, n + 1 steps with the closing one. A sidestep's outer foot may land
// nominal + max_lateral from the support, its inner one uneven_min_separation (0.17 m) from it:
// 0.08 m and 0.02 m of base motion per two steps, where the equal alternating gait allows 0.03 m
// a step (min_foot_separation 0.16 m) and closing up 0.08 m per two steps.
#pragma once

#include <algorithm>
#include <cmath>

namespace humanoid_mldof {
namespace common {

struct UnevenSplit {
  int n = 0;  // sub-moves; 0: none takes fewer steps
  double outer = 0.0, inner = 0.0;
  // Shares each foot's landing accepts, at least outer and inner (further splits scale them).
  double outer_max = 0.0, inner_max = 0.0;
};

/// The fewest sub-moves n, n + 1 < steps, whose shares fit what each foot's landing test accepts
/// (ok_outer(f), ok_inner(f): the sub-move exp(f·ξ); f = 0, the nominal stance, is taken as
/// accepted and the accepted shares as [0, largest]), and those shares, both scaled by one
/// factor (the landings keep the same share of their limits). The largest shares are bracketed
/// by bisection until n is decided and they are known to 1 % (at most 40 halvings); the
/// callers re-test the shares.
/// `above`: a share both feet reject (e.g. 1 / (lead - 1) when no foot takes lead - 1 equal
/// sub-moves), else 1.
/// `count_only`: returns as soon as n is decided, with the shares accepted so far (lower, as
/// accepted; a step count needs no more: the bisection's later halvings never change n).
template <class OkOuter, class OkInner>
UnevenSplit unevenSplit(OkOuter&& ok_outer, OkInner&& ok_inner, int steps, double above = 1.0,
                        bool count_only = false) {
  // [lo, hi]: lo accepted (or 0), hi rejected (or 1 and accepted).
  double o_lo = 0.0, o_hi = above, i_lo = 0.0, i_hi = above;
  if (above >= 1.0 && ok_outer(1.0)) o_lo = 1.0;
  if (above >= 1.0 && ok_inner(1.0)) i_lo = 1.0;
  auto total = [](int n, double o, double i) { return ((n + 1) / 2) * o + (n / 2) * i; };
  // The smallest n from 2 with total(n, o, i) >= 1 (about 2 / (o + i)), or steps - 1.
  auto fewest = [&](double o, double i) {
    const double pair = o + i;
    int n = pair > 0.0 ? static_cast<int>(std::min<double>(steps, 2.0 / pair)) - 3 : steps;
    n = std::max(n, 2);
    // The count starts at most at the smallest n with total(n) >= 1, which the rounded total
    // (monotone in n) reaches no earlier than 2k >= 2 / pair or 2k + 1 with k >= (1 - o) / pair,
    // less a margin far above its rounding: the same n, without counting up from 2 / pair - 3.
    if (pair > 0.0) {
      auto k_from = [&](double x) {
        return std::ceil(std::min<double>(steps, x) * (1.0 - 1e-9) - 1e-9);
      };
      const double e = std::min(2.0 * k_from(1.0 / pair), 2.0 * k_from((1.0 - o) / pair) + 1.0);
      n = std::max(n, std::min(static_cast<int>(e), steps - 1));
    }
    for (; n + 1 < steps && total(n, o, i) < 1.0;) ++n;
    return n;
  };
  for (int round = 0;; ++round) {
    // The smallest n the upper ends allow; feasible when the lower ends allow it too.
    int n = fewest(o_hi, i_hi);
    if (n + 1 >= steps) return {};
    const double t = total(n, o_lo, i_lo);
    // Decided; the shares then to within 1 % of the largest (n stays: lo only grows).
    const bool o_known = o_hi - o_lo <= 1e-2 * o_lo, i_known = i_hi - i_lo <= 1e-2 * i_lo;
    if (t >= 1.0 && ((o_known && i_known) || count_only))
      return {n, o_lo / t, i_lo / t, o_lo, i_lo};
    if (round == 40) {  // n or the next one the lower ends allow
      for (; n + 1 < steps; ++n)
        if (const double u = total(n, o_lo, i_lo); u >= 1.0)
          return {n, o_lo / u, i_lo / u, o_lo, i_lo};
      return {};
    }
    if (o_lo < o_hi && (t < 1.0 || !o_known)) {
      const double mid = 0.5 * (o_lo + o_hi);
      (ok_outer(mid) ? o_lo : o_hi) = mid;
    }
    if (i_lo < i_hi && (t < 1.0 || !i_known)) {
      const double mid = 0.5 * (i_lo + i_hi);
      (ok_inner(mid) ? i_lo : i_hi) = mid;
    }
  }
}

}  // namespace common
}  // namespace humanoid_mldof
