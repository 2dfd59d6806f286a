#pragma once
// The most stable point of a stability boundary (the largest critical `solve_for` along it),
// and that point continued in a third parameter (section 5 of Wang, Jackson & Sundaresan 1997:
// how the stable domain grows with e_p). The sensitivity scene renders both.
#include <string>
#include <vector>

#include "neutral/neutral/neutral_curve.hpp"

namespace nc {

// The largest critical mu of a traced curve: at a switch (exact), smooth (the vertex of the
// parabola through the largest row and its neighbours), or at an end of the traced range
// ("edge").
struct Extreme {
  bool found = false;
  double along = 0, mu = 0, K = 0;
  Symmetry symmetry = Symmetry::Symmetric;
  std::string kind;  // switch, smooth, edge
  int row = -1;      // the largest row
  int switch_index = -1;
};
Extreme most_stable(const NeutralCurve& c);

// The largest dominant growth at mu = o.mu_max over `along` at o.from, the middle and o.to (full
// spectra over o.K_grid): the evidence for "stable throughout" where no boundary is found.
double growth_at_mu_max(const PdeProblem& problem, const Grid& grid, std::vector<double> p, const TraceOptions& o);

// One value of the continued parameter: the most stable point found (`found`), or none because
// the trace stopped before the maximum (`stopped`, the tracer's message) or because no
// boundary lies below mu_max: the flow stable there (`stable`, with the growth there), or not
// (`unstable`: no boundary traced where one must be; the continuation ends at that value).
struct MostStableStep {
  double value = 0;
  std::string status;  // found, stopped, stable, unstable
  Extreme point;
  double error = 0;    // the largest estimate of the window's rows and switches (a bound for its maximum)
  std::string stopped;  // a trace that stopped part-way, found or not (empty: none did)
  double growth_at_mu_max = 0;
};

// The most stable point continued in parameter `parameter` over `steps` values from lo to hi
// (one value if lo == hi): at each value the boundary traced over [centre -+ window] of `along`
// (the options' plane; centre `near` at first, then the previous maximum), the window moved
// (at most four times) until the maximum is inside it.
std::vector<MostStableStep> continue_most_stable(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p,
                                                 int parameter, double lo, double hi, int steps, double near,
                                                 double window, const TraceOptions& o);

}  // namespace nc
