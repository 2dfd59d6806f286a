#pragma once
// The growth rate on a grid of two axes by brute force (full spectra at every point), the
// paper's way of drawing a stability boundary and the independent check of a traced one. An
// axis sets a parameter, 1 / a parameter (a derived column such as granular flow's d/Delta,
// sampled evenly in itself), or the wavenumber: with a wavenumber axis each point is the least
// stable mode at that K, else the dominant mode over a K grid. The points are independent
// cases (parallel_cases.hpp): threads and MPI ranks share them, the result the same.
#include <string>
#include <vector>

#include "neutral/core/parallel_cases.hpp"
#include "neutral/stability/stability_point.hpp"

namespace nc {

struct MapAxis {
  std::string column;       // what it sets, as error messages name it: the parameter or the wavenumber
  int param = -1;           // the parameter it sets; -1: the wavenumber
  bool reciprocal = false;  // the parameter is 1 / the axis value
  double lo = 0, hi = 0;    // in axis values
  int n = 2;
  double value(int i) const { return lo + (hi - lo) * i / (n - 1); }
  // The parameter's value at an axis value, and the axis value at a parameter value (1/v is its
  // own inverse).
  double parameter(double v) const { return reciprocal ? 1.0 / v : v; }
};

// One point: x, y the values the axes set (parameters, or K); error the mode's relative error
// estimate (dispersion.hpp), growth_error = error |Omega| (absolute: the growth crosses zero).
struct MapCell {
  double x = 0, y = 0, growth = 0, K = 0, error_estimate = 0, growth_error = 0;
  char symmetry = '-';
};

// The parameter vector of a cell (p with the axes' parameters set), and its wavenumber in K if
// an axis sets it.
std::vector<double> map_point(std::vector<double> p, const MapAxis& x, const MapAxis& y, const MapCell& c, double& K);

// The map in rows of y (cell j x.n + i at x.value(i), y.value(j)). Ks: the K grid of a map
// whose axes are both parameters (unused otherwise). A point that fails throws SolveError
// naming it.
std::vector<MapCell> growth_map(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p,
                                const MapAxis& x, const MapAxis& y, const std::vector<double>& Ks,
                                const CaseOptions& options = {});

}  // namespace nc
