#pragma once
// A solved base state and the ways to obtain one.
#include <string>
#include <vector>

#include "neutral/base/base_system.hpp"

namespace nc {

struct BaseState {
  Eigen::VectorXd x;        // unknowns of the BaseSystem
  std::vector<double> p;    // every parameter, the base unknowns included
  NewtonResult newton;      // how the final Newton solve went
  double residual = 0;      // max-norm of F at x
};

// Solves F(x; p) = 0 by Newton from the problem's guess; if that fails, solves at the
// problem's default parameters and follows each parameter that differs to its target by
// pseudo-arclength continuation (LOCA), then polishes by Newton. Throws SolveError on failure.
BaseState solve_base_state(const BaseSystem& system, const std::vector<double>& p);
// Newton from a nearby solved state (warm start).
BaseState solve_base_state_from(const BaseSystem& system, const std::vector<double>& p, const BaseState& warm);

// The problem's named results (A, mean velocity, flux, ...) and the nodal full fields q[f][i].
std::vector<std::pair<std::string, double>> summarize(const BaseSystem& system, const BaseState& state);
std::vector<std::vector<double>> nodal_fields(const BaseSystem& system, const BaseState& state);

// The state of `from` interpolated onto the grid of `to` (the same problem), as a warm start.
BaseState interpolate_state(const BaseSystem& from, const BaseState& state, const BaseSystem& to);

// Relative error estimates of summarize(system, state), one per value: the same state
// re-converged on `check` (the check grid, 1.5 N) by a warm Newton from the interpolated state
// (one to three steps), |v_N - v_check| / |v_check| times error_factor(grid), at least
// base_state_floor(grid). The check state is stored in *check_state if given.
std::vector<double> summary_errors(const BaseSystem& system, const BaseState& state, const BaseSystem& check,
                                   BaseState* check_state = nullptr);

class SolveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace nc
