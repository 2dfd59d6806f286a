#pragma once
// The neutral curve mu(K) of one eigenvalue branch at fixed other parameters: at each
// wavenumber K the bordered system of NeutralSystem with unknowns (omega, mu) only,
//
//     Re g(omega, K, mu) = Im g(omega, K, mu) = 0,
//
// continued in K by LOCA's pseudo-arclength Stepper, so that folds in K (the nose of a
// neutral tongue, where the curve turns back to smaller K) are passed. The unknown is ln mu:
// mu spans decades along a tongue (Re from 5772 to 1e6 for plane Poiseuille flow).
//
// The curve is traced from its point at a given K both ways: towards smaller K until K_min
// (or mu > mu_max), and towards larger K, through any fold, until K is back at K_min, reaches
// K_max, or mu > mu_max. Its smallest mu, refined by the bordered critical-point Newton
// (solve_critical_point: Re dOmega/dK = 0 added), is the critical point.
#include <functional>
#include <string>
#include <vector>

#include "neutral/neutral/neutral_system.hpp"

namespace nc {

struct WavenumberCurveOptions {
  std::string solve_for;            // the parameter solved for, by name (Re, Ra)
  double K = 1;                     // the wavenumber of the first point (p[mu] its guess)
  const Symmetry* only = nullptr;   // the class of the branch (else the least stable at K)
  double K_min = 0.1, K_max = 10;   // range of K
  double mu_max = 1e6;              // tracing ends where mu exceeds this
  double max_step = 0.05;           // LOCA's largest arclength step
  int max_steps = 400;              // per direction
  std::function<void(const std::string&)> progress;
};

struct WavenumberCurvePoint {
  double K = 0, mu = 0, omega = 0;
  bool lower = true;  // on the arc from the critical point towards smaller K (else larger K)
  double speed() const { return -omega / K; }
};

struct WavenumberCurve {
  Symmetry symmetry = Symmetry::Symmetric;
  std::vector<WavenumberCurvePoint> points;  // in order along the curve, from the lower end
  int minimum = -1;                          // index of the traced point with the smallest mu
  NeutralPoint critical;                     // that point refined by solve_critical_point
  std::vector<int> folds;                    // indices of the points where K turns (largest or smallest K)
  bool complete = false;
  std::string message;
};

WavenumberCurve trace_wavenumber_curve(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p,
                                       const WavenumberCurveOptions& options);

}  // namespace nc
