#pragma once
// Everything the stability of one parameter point needs: the base state solved on the main
// grid and on the check grid (about 1.5 N, same method), and their dispersion relation.
#include <memory>

#include "neutral/stability/dispersion.hpp"

namespace nc {

// The grid of about 1.5 N points with the same method, for the spurious-mode check.
Grid check_grid(const Grid& g);

class StabilityPoint {
 public:
  // keep_unconfirmed, screening: see DispersionRelation (modes the checks reproduce only to 10%
  // are kept and flagged rather than dropped; spectra without vectors to about 1e-9 only).
  StabilityPoint(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p, bool keep_unconfirmed = false,
                 bool screening = false);
  const BaseSystem& check_system() const { return check_; }
  const BaseState& check_state() const { return check_state_; }
  const DispersionRelation& dispersion() const { return *relation_; }
  const BaseSystem& system() const { return fine_; }
  const BaseState& state() const { return fine_state_; }

 private:
  BaseSystem fine_, check_;
  BaseState fine_state_, check_state_;
  std::unique_ptr<DispersionRelation> relation_;
};

// The least stable physical mode at K over both symmetry classes (or one, if given).
Mode least_stable(const DispersionRelation& d, double K, const Symmetry* only = nullptr, bool vectors = false);

struct Maximum {
  Mode mode;            // at the refined K
  int evaluations = 0;
};

// Maximises the growth of the least stable mode of class s over K in [a, c], given a
// bracketing b with growth(b) >= growth(a), growth(c): Brent's method to |dK| < tol.
Maximum maximise_growth(const DispersionRelation& d, Symmetry s, double a, double b, double c, double tol = 1e-7);

// The dominant mode over K and both classes: the largest growth on the grid Ks, refined by
// maximise_growth between its neighbours and polish_maximum. A largest growth at an end of Ks is probed inside
// the first (last) interval, halving towards the end: an interior maximum found there is
// refined; if the end itself stays highest, the maximum is not bracketed and
// std::runtime_error asks for a wider range.
Maximum dominant_mode(const DispersionRelation& d, const std::vector<double>& Ks);

// Error estimates of a dominant mode m (a maximum of the growth over K), from the main grid and
// the check grid (1.5 N) evaluated at m.K and m.K (1 +- 0.02) by shift-invert: the growth's
// vertex on each grid gives K's error, the eigenvalue's distance Omega's. Relative, each times
// error_factor(grid), at least the round-off floor.
// K's error adds the solver's part, |g'/g''| at m.K (g the growth; g' from the eigenvectors).
// A frequency below its own absolute error (a stationary mode) is relative to |Omega|, a speed
// below its own to |Omega| / K.
struct MaximumErrors {
  double K = 0, growth = 0, frequency = 0, speed = 0;  // relative to |K|, |growth|, |frequency|, |speed|
  double growth_absolute = 0;                          // on Re(Omega)
  double frequency_absolute = 0;                       // on Im(Omega)
  double largest() const;
};
MaximumErrors maximum_errors(const DispersionRelation& d, const Mode& m);

// Re dOmega/dK of the eigenvalue of class s nearest sigma at K (that eigenvalue in *omega):
// psi^H L_K phi / psi^H B phi from its eigenvectors (dense); on the sparse path the central
// difference of converged eigenvalues. NaN where no eigenpair settles.
double growth_slope(const DispersionRelation& d, double K, Symmetry s, cd sigma, cd* omega);

// A maximum of the growth found by Brent (maximise_growth), moved to the root of the growth's
// slope by secant steps: Brent's K at a flat maximum is set by the growth's round-off (5e-6
// at point A, whatever the grid), the slope's root to about 1e-10. Brent's result where the
// secant leaves 2% of K, meets no negative curvature, or lands on another mode.
Maximum polish_maximum(const DispersionRelation& d, const Maximum& brent);

// The same from a scan already made: best[k] = (growth, class) of the least stable mode at Ks[k].
Maximum refine_dominant(const DispersionRelation& d, const std::vector<double>& Ks,
                        const std::vector<std::pair<double, Symmetry>>& best);

}  // namespace nc
