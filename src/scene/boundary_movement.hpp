#pragma once
// How far the most stable point and the switches of a traced boundary move per change of a
// material or wall parameter, to first order, from the boundary's gradient
// (boundary_gradient.hpp) instead of a family of traced curves (issue 13).
//
// - A switch moves as the crossing of its two branches (switch_gradient).
// - A smooth maximum of mu along the curve (the most stable point inside one branch) moves by
//     d mu*/dp = mu_p(along*)                  (envelope: mu_along = 0 there)
//     d along*/dp = -mu_{along p} / mu_{along along},
//   both from the parabolas through the three rows around it (their mu and their mu_p).
// - A maximum at an end of the traced range stays at that end: d along = 0, d mu = mu_p.
#include <string>
#include <vector>

#include "neutral/neutral/boundary_gradient.hpp"
#include "neutral/neutral/most_stable.hpp"
#include "neutral/neutral/neutral_curve.hpp"

namespace nc {

struct PointMovement {
  std::string point;  // "most_stable" or "switch <k>"
  std::string kind;   // switch, smooth, edge
  double along = 0, mu = 0;
  bool has_gradient = false;  // false where the rows do not determine it (a switch without both rows)
  std::vector<double> dalong_dp, dmu_dp;  // per parameter of `grads` after its first (along)
};

// grads: one per curve row, each in {along, p_1, ...}; a row whose gradient was not computed has
// an empty dmu_dp (only the rows of movement_rows are read).
std::vector<PointMovement> boundary_movement(const NeutralCurve& c, const std::vector<BoundaryGradient>& grads);
// The rows boundary_movement reads (for a re-computation on the check grid).
std::vector<int> movement_rows(const NeutralCurve& c);

// The row of `branch` at switch s (the tracer writes the row of each branch at a crossing of two
// branches), or -1 where it wrote none (a long-wave onset turning into a finite-K one where
// a4 = 0: the branches meet tangentially and the crossing formula does not apply).
int switch_row(const NeutralCurve& c, const BranchSwitch& s, int branch);

}  // namespace nc
