#pragma once
// Shared set-up for tests (and benchmarks) of the granular channel.
#include <cmath>
#include <vector>

#include "granular_channel/granular_channel.hpp"
#include "neutral/base/base_state.hpp"
#include "neutral/neutral/neutral_curve.hpp"

namespace nc::testing {

inline std::vector<double> granular_params(double nubar, double width, double e_w) {
  granular::GranularChannel problem;
  std::vector<double> p;
  for (const auto& info : problem.parameters()) p.push_back(info.default_value);
  p[granular::kNubar] = nubar;
  p[granular::kWidth] = width;
  p[granular::kEw] = e_w;
  return p;
}

inline double summary_value(const BaseSystem& s, const BaseState& st, const std::string& name) {
  for (const auto& [n, v] : summarize(s, st))
    if (n == name) return v;
  return NAN;
}

// n wavenumbers from a to b in geometric progression (the K grids of brute-force checks).
inline std::vector<double> geometric_K(double a, double b, int n) {
  std::vector<double> k;
  for (int i = 0; i < n; ++i) k.push_back(a * std::pow(b / a, static_cast<double>(i) / (n - 1)));
  return k;
}

// Tracing options for a granular boundary in (nubar, width): the critical width followed in
// nubar, safety-net K grid of n_K geometric values from 0.01 to 8.
inline TraceOptions nubar_trace(double from, double to, double mu_min, double mu_max, double chunk, double max_step,
                                int n_K) {
  TraceOptions o;
  o.along = "nubar";
  o.solve_for = "width";
  o.from = from;
  o.to = to;
  o.mu_min = mu_min;
  o.mu_max = mu_max;
  o.chunk = chunk;
  o.max_step = max_step;
  o.K_grid = geometric_K(0.01, 8, n_K);
  return o;
}

}  // namespace nc::testing
