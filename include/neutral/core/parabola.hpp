#pragma once
// The peak of a sampled smooth curve, refined by the vertex of the parabola through three
// samples (unequal spacing allowed): the sweep's maxima and the sensitivity scene's most
// stable point both use it.
#include <utility>

namespace nc {

// Vertex (x, y) of the parabola through (x0, y0), (x1, y1), (x2, y2) with y1 the largest; the
// middle sample itself if the parabola is not concave.
inline std::pair<double, double> parabola_vertex(double x0, double x1, double x2, double y0, double y1, double y2) {
  const double d01 = (y1 - y0) / (x1 - x0), d12 = (y2 - y1) / (x2 - x1), a = (d12 - d01) / (x2 - x0);
  if (a >= 0) return {x1, y1};
  const double xv = 0.5 * (x0 + x1) - d01 / (2 * a);
  return {xv, y0 + d01 * (xv - x0) + a * (xv - x0) * (xv - x1)};
}

}  // namespace nc
