#pragma once
// The base state followed by pseudo-arclength continuation (LOCA) in one parameter (figure 5
// of Wang, Jackson & Sundaresan 1997: mean velocity and flux against nubar), every point with
// its named results and their error estimates against the check grid, and where a named
// result peaks along the sweep. The base_sweep scene renders it.
#include <string>
#include <utility>
#include <vector>

#include "neutral/base/base_state.hpp"

namespace nc {

struct SweepPoint {
  std::vector<double> p;                                // every parameter, the base unknowns included
  std::vector<std::pair<std::string, double>> summary;  // summarize()
  std::vector<double> errors;                           // summary_errors(), one per summary value
};

// From p with p[parameter] = from to `to`, steps at most max_step (LOCA's first step a
// quarter of it). Throws SolveError (with LOCA's message) if the continuation ends early.
std::vector<SweepPoint> base_sweep(const BaseSystem& system, const BaseSystem& check, std::vector<double> p,
                                   int parameter, double from, double to, double max_step);

// The value named `name` at a point: a summary value of that name, else the parameter.
double sweep_value(const PdeProblem& problem, const SweepPoint& pt, const std::string& name);

// Where the value `name` peaks along the points in `x` (each a summary or parameter name): the
// vertex of the parabola through the largest sample and its neighbours (the curve is smooth,
// the steps small), with the largest error estimate of those samples if `name` is a summary
// value (the vertex adds the steps' interpolation error, not a discretisation error).
struct SweepPeak {
  double at = 0, value = 0, error = 0;
};
SweepPeak sweep_peak(const PdeProblem& problem, const std::vector<SweepPoint>& pts, const std::string& x,
                     const std::string& name);

}  // namespace nc
