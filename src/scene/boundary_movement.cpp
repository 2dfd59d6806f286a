#include "boundary_movement.hpp"

#include <algorithm>
#include <cmath>

namespace nc {

int switch_row(const NeutralCurve& c, const BranchSwitch& s, int branch) {
  for (size_t i = 0; i < c.points.size(); ++i)
    if (c.points[i].branch == branch && std::abs(c.points[i].along - s.along) <= 1e-12 * std::abs(s.along))
      return static_cast<int>(i);
  return -1;
}

namespace {

// The movement of switch s from its two rows' gradients, if the tracer wrote both.
PointMovement switch_movement(const NeutralCurve& c, const std::vector<BoundaryGradient>& grads, const BranchSwitch& s) {
  PointMovement m;
  m.kind = "switch";
  m.along = s.along, m.mu = s.mu;
  const int i = switch_row(c, s, s.from_branch), k = switch_row(c, s, s.to_branch);
  if (i < 0 || k < 0) return m;
  const SwitchGradient g = switch_gradient(grads[i], grads[k]);
  m.has_gradient = true;
  m.dalong_dp = g.dalong_dp, m.dmu_dp = g.dmu_dp;
  return m;
}

// A smooth maximum between rows k - 1, k, k + 1 of one branch (x = along, y = mu, q = mu_p):
// the parabolas' derivatives at the vertex.
PointMovement smooth_movement(const NeutralCurve& c, const std::vector<BoundaryGradient>& grads, const Extreme& e) {
  PointMovement m;
  m.kind = e.kind;
  m.along = e.along, m.mu = e.mu;
  const int k = e.row;
  const double x0 = c.points[k - 1].along, x1 = c.points[k].along, x2 = c.points[k + 1].along;
  // Divided differences: f(x) = f0 + f01 (x - x0) + f012 (x - x0)(x - x1).
  auto slope_and_curvature = [&](double f0, double f1, double f2) {
    const double f01 = (f1 - f0) / (x1 - x0), f12 = (f2 - f1) / (x2 - x1), f012 = (f12 - f01) / (x2 - x0);
    return std::make_pair(f01 + f012 * (2 * e.along - x0 - x1), 2 * f012);
  };
  const double mu_aa = slope_and_curvature(c.points[k - 1].mu, c.points[k].mu, c.points[k + 1].mu).second;
  if (!(mu_aa < 0)) return m;
  m.has_gradient = true;
  for (size_t j = 1; j < grads[k].dmu_dp.size(); ++j) {
    const double q0 = grads[k - 1].dmu_dp[j], q1 = grads[k].dmu_dp[j], q2 = grads[k + 1].dmu_dp[j];
    const double q01 = (q1 - q0) / (x1 - x0), q012 = ((q2 - q1) / (x2 - x1) - q01) / (x2 - x0);
    m.dmu_dp.push_back(q0 + q01 * (e.along - x0) + q012 * (e.along - x0) * (e.along - x1));
    m.dalong_dp.push_back(-slope_and_curvature(q0, q1, q2).first / mu_aa);
  }
  return m;
}

}  // namespace

std::vector<int> movement_rows(const NeutralCurve& c) {
  std::vector<int> rows;
  for (const auto& s : c.switches)
    for (int b : {s.from_branch, s.to_branch})
      if (switch_row(c, s, b) >= 0) rows.push_back(switch_row(c, s, b));
  const Extreme e = most_stable(c);
  if (e.found && e.kind != "switch")
    for (int k = std::max(0, e.row - 1); k <= std::min<int>(e.row + 1, c.points.size() - 1); ++k) rows.push_back(k);
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  return rows;
}

std::vector<PointMovement> boundary_movement(const NeutralCurve& c, const std::vector<BoundaryGradient>& grads) {
  std::vector<PointMovement> out;
  const Extreme e = most_stable(c);
  if (e.found) {
    PointMovement m;
    if (e.kind == "switch") {
      m = switch_movement(c, grads, c.switches[e.switch_index]);
    } else if (e.kind == "smooth" && e.along != c.points[e.row].along) {
      m = smooth_movement(c, grads, e);
    } else {
      // At an end of the range, or a kink without a switch: the row itself, held in `along`.
      m.kind = e.kind;
      m.along = e.along, m.mu = e.mu;
      m.has_gradient = true;
      const auto& g = grads[e.row].dmu_dp;
      m.dmu_dp.assign(g.begin() + 1, g.end());
      m.dalong_dp.assign(m.dmu_dp.size(), 0.0);
    }
    m.point = "most_stable";
    out.push_back(m);
  }
  for (size_t k = 0; k < c.switches.size(); ++k) {
    PointMovement m = switch_movement(c, grads, c.switches[k]);
    m.point = "switch " + std::to_string(k + 1);
    out.push_back(m);
  }
  return out;
}

}  // namespace nc
