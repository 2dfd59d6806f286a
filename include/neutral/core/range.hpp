#pragma once
// An interval of admissible values, open or closed at each end. It is the one range check of
// the tool: scene keys, a problem's parameters (in the scene file, in eigenfunction panels and
// at the ends of a sweep) and the parameter points the stability layer is asked for all go
// through contains().
#include <cmath>
#include <string>

namespace nc {

struct Range {
  double min = -HUGE_VAL, max = HUGE_VAL;
  bool min_inclusive = true, max_inclusive = true;

  bool contains(double v) const {
    const bool low = min_inclusive ? v < min : v <= min;
    const bool high = max_inclusive ? v > max : v >= max;
    return !low && !high;
  }
  // The rule in words for `name`: "0 <= e_w <= 1", "width > 0"; empty when unbounded.
  std::string describe(const std::string& name) const;
};

}  // namespace nc
