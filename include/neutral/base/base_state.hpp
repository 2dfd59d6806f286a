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

class SolveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace nc
