#pragma once
// Shared set-up for tests of the granular channel base state.
#include <vector>

#include "granular_channel/granular_channel.hpp"
#include "neutral/base/base_state.hpp"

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

}  // namespace nc::testing
