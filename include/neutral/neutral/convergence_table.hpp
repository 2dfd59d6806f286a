#pragma once
// The critical point of one branch at increasing N for each discretisation, with the wall time
// of each solve: error against run time, the measure of a method's worth (the scene
// convergence). The branch is fixed on the finest Chebyshev grid (resolution-checked); every
// other grid starts from its raw eigenvalue nearest that mode, so coarse grids show their real
// error. Each resolution is a case (parallel_cases.hpp), one at a time in each process so that
// its seconds are those of a solve alone; under mpirun the ranks share them out.
#include <functional>
#include <string>
#include <vector>

#include "neutral/core/problem.hpp"

namespace nc {

struct Resolution {
  std::string method;  // "chebyshev", or "fd<order>"
  int N = 0;
  int order = 0;       // finite-difference order; 0: Chebyshev
};

struct ConvergenceRow {
  std::string method;
  int N = 0;
  double seconds = 0, K = 0, mu = 0, omega = 0;
};

// Chebyshev resolutions cheb (ascending, at least one) then each order's fd resolutions; p[mu]
// and K the guesses. progress gets each row's log line in resolution order. A resolution whose
// solve fails throws SolveError naming it.
std::vector<ConvergenceRow> convergence_table(const PdeProblem& problem, const std::vector<double>& p, int mu, double K,
                                              const std::vector<int>& cheb, const std::vector<int>& fd,
                                              const std::vector<int>& orders,
                                              const std::function<void(const std::string&)>& progress = {});

}  // namespace nc
