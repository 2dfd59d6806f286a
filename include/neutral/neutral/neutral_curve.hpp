#pragma once
// The stability boundary traced directly: the neutral point of the dominant branch followed
// in one parameter (`along`, e.g. nubar) by LOCA's pseudo-arclength Stepper on the bordered
// system (omega, K, mu), mu the other parameter (e.g. the width), no contour map on the way.
//
// Where the optimal K falls below long_wave_K the onset is long-wave: the branch is then the
// mass mode's Re Omega = 0 at a small fixed K (Omega = -i c1 K + a2 K^2 + ..., so this is
// a2 = 0 to O(K^2)), traced the same way with unknowns (omega, mu), and its rows are labelled.
//
// Branch switches: every check_period accepted steps, and at the end of every chunk, the
// dominant growth over a K grid and both classes (full spectra, the safety net) is computed
// just on the stable side of the traced point. A positive value means another mode (or the
// same mode at another K) is unstable first: the switch is located by bisection in `along`,
// recorded, and tracing continues along the new dominant branch from there.
#include <functional>
#include <string>
#include <vector>

#include "neutral/neutral/neutral_system.hpp"

namespace nc {

struct CurvePoint {
  double along = 0, mu = 0, K = 0, omega = 0;
  Symmetry symmetry = Symmetry::Symmetric;
  int branch = 0;
  bool long_wave = false;
};

struct BranchSwitch {
  double along = 0, mu = 0;
  int from_branch = 0, to_branch = 0;
  Symmetry from_symmetry = Symmetry::Symmetric, to_symmetry = Symmetry::Symmetric;
  double K_from = 0, K_to = 0;
  bool long_wave_from = false, long_wave_to = false;
};

struct TraceOptions {
  int along = 0, mu = 0;            // parameter indices
  double from = 0, to = 0;          // range of `along`
  double mu_min = 0, mu_max = 0;    // where to look for the first boundary point (brute force)
  double chunk = 0.05;              // LOCA runs between safety-net checks, in `along`
  double max_step = 0.01;
  std::vector<double> K_grid;       // for the safety net and the first point
  double long_wave_K = 0.02;        // optimal K below this: long-wave onset
  double long_wave_probe = 1e-2;    // the small K of the long-wave condition (error a4 K^2 in a2)
  double stable_side = 1e-3;        // the safety net looks at mu (1 - stable_side)
  double switch_tolerance = 1e-4;   // bisection in `along` to this
  std::function<void(const std::string&)> progress;  // one line per chunk and per switch
};

struct NeutralCurve {
  std::vector<CurvePoint> points;
  std::vector<BranchSwitch> switches;
  bool complete = false;
  std::string message;
  int safety_checks = 0;
};

NeutralCurve trace_neutral_curve(const PdeProblem& problem, const Grid& grid, std::vector<double> p,
                                 const TraceOptions& options);

}  // namespace nc
