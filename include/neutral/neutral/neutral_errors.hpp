#pragma once
// Error estimates of neutral points, neutral curves and their branch switches (issue 10): each
// point re-converged on the check grid (check_grid: about 1.5 N, same method) from the point
// the run converged on N, its change there times error_factor(grid) (the rule the base-state
// and eigenvalue estimates use; docs/accuracy.md measures it against true errors).
//
// A finite-K point (omega, K, mu) is re-converged by the bordered Newton on the check grid
// (neutral_system.hpp), warm: the check grid's base state by the PencilCache's tangent predictor
// and chord from the last one, the borders from the previous point of the same branch or, at a
// branch's first point, by one step of inverse iteration at Omega = i omega (one LU). A
// long-wave point (a2 = 0 exactly, long_wave.hpp) is re-converged by a secant-free Newton on a2
// in mu, da2/dmu along the base tangent (one assembly), as the tracer solves it on N.
//
// A switch at a codimension-2 point (two branches neutral at one (along, mu)) moves with both
// branches: with delta_i the change of branch i's neutral mu at the switch's `along` and s_i
// its slope dmu/dalong there (from the traced rows), the crossing moves by
//     d_along = (delta_to - delta_from) / (s_from - s_to),   d_mu = delta_from + s_from d_along.
// A switch where the hump leaves K = 0 (a2 = a4 = 0 on the long-wave branch) moves by
// d_along = -a4 / (da4/dalong) on the check grid's long-wave curve. A finite-K branch joining
// the long-wave branch where its optimal K falls below long_wave_K (a threshold, not a
// crossing) carries the larger of its two rows' errors.
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "neutral/neutral/neutral_curve.hpp"
#include "neutral/neutral/neutral_system.hpp"
#include "neutral/neutral/wavenumber_curve.hpp"

namespace nc {

struct CheckedPoint {
  double mu = 0, K = 0, omega = 0;  // on the check grid
  double a4 = 0;                    // long-wave points: a4 there
  double along = NAN;               // long_wave with free >= 0: the free parameter's value
  bool converged = false;
  std::string message;              // why not, with the last residual
};

// Re-converges neutral points of one run on its check grid; keeps warm state between calls.
class NeutralPointChecker {
 public:
  // on_grid: re-converge on `grid` itself rather than on its check grid (a neutral point on any
  // grid from a nearby one, e.g. the true error against a much finer N in the tests).
  NeutralPointChecker(const PdeProblem& problem, const Grid& grid, std::vector<double> p, int mu_index, bool on_grid = false);
  // A finite-K point of branch `branch` (any id: points of one id share borders) at the
  // parameters p (mu included).
  CheckedPoint finite_k(int branch, Symmetry s, const std::vector<double>& p, double omega, double K);
  // A point of a neutral curve at fixed wavenumber (wavenumber_curve.hpp) of branch `branch`:
  // (omega, mu) re-converged at the row's K (free = 2), or (omega, K) at its mu (free = 1, where
  // the curve is steep in K: a fold).
  CheckedPoint holding(int branch, Symmetry s, const std::vector<double>& p, double omega, double K, int free);
  // A long-wave point (a2 = 0) of branch `branch` at p; c1 picks the mass mode's branch of the
  // expansion where L0 has more than one null vector. free >= 0: a2 = 0 solved for that
  // parameter instead of mu (its value in CheckedPoint::along): where the curve is steep in
  // mu its root at fixed mu exists when the one at fixed `along` may not.
  CheckedPoint long_wave(int branch, const std::vector<double>& p, double c1, int free = -1);
  const Grid& check_grid() const { return cache_->system().grid(); }

 private:
  void inverse_iteration_borders(NeutralSystem& ns, const std::vector<double>& p, double omega, double K);
  const PdeProblem& problem_;
  std::shared_ptr<PencilCache> cache_;
  std::vector<double> p_;
  int mu_;
  std::map<int, std::unique_ptr<NeutralSystem>> systems_;
  std::map<int, Eigen::VectorXcd> q0_;  // long-wave branches: the last q0 on the check grid
};

// The relative error estimate of a value v on N from its check-grid value vc:
// error_factor(grid) |v - vc| / max(|vc|, scale_floor), at least eigenvalue_floor(grid).
double check_error(const Grid& grid, double v, double vc, double scale_floor = 1e-300);

struct CurveErrors {
  std::vector<double> rows;              // relative error of mu, one per curve point
  std::vector<double> rows_K;            // relative error of K (0 on long-wave rows)
  std::vector<double> switches;          // relative error of mu at each switch
  std::vector<double> switches_along;    // relative error of along at each switch
  double largest = 0;                    // over rows and switches (mu and along)
  int check_N = 0;
  double seconds = 0;                    // wall time of the estimates
};

// One row of a traced curve re-converged on the check grid.
struct RowCheck {
  double delta = 0;    // mu on the check grid minus the row's
  double a4 = 0;       // long-wave rows: a4 on the check grid
  double shift = NAN;  // long-wave rows whose root at the row's `along` was not found: the
                       // `along` shift of the one at the row's mu (delta then from the slope)
  double error = 0, error_K = 0;  // relative, of mu and of K (0 on long-wave rows)
};

// One strand of a curve's error estimates: its rows re-converged on the check grid one after
// another, each warm from the last (NeutralPointChecker). row() throws SolveError naming the
// row (along, mu), the check grid and the last residual where the re-convergence fails.
class RowChecker {
 public:
  RowChecker(const PdeProblem& problem, const Grid& grid, std::vector<double> p, const TraceOptions& options);
  RowCheck row(const CurvePoint& r);

 private:
  const Grid& grid_;
  std::vector<double> p_;
  std::string along_name_, mu_name_;
  int along_, mu_;
  NeutralPointChecker checker_;
};

// A curve's estimates from its rows' checks (one per row, in order): the switches' from the
// rows' changes and slopes (above); seconds left 0.
CurveErrors curve_errors(const Grid& grid, const TraceOptions& options, const NeutralCurve& curve,
                         const std::vector<RowCheck>& rows);

// Every row and switch of a traced curve. Throws SolveError naming the row (along, mu), the
// check grid and the last residual where a re-convergence fails.
CurveErrors estimate_curve_errors(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p,
                                  const TraceOptions& options, const NeutralCurve& curve);

// The rows of a neutral curve at fixed wavenumber (wavenumber_curve.hpp): each row's mu
// re-converged at its K on the check grid, relative error of mu; where the check grid's curve
// has no point at that K near it (a fold, where mu(K) turns back), its K at its mu instead
// (of_K). Throws SolveError naming the row where neither converges.
struct FixedKError {
  double error = 0;
  bool of_K = false;
};
std::vector<FixedKError> estimate_wavenumber_curve_errors(const PdeProblem& problem, const Grid& grid,
                                                          const std::vector<double>& p, int mu_index,
                                                          const WavenumberCurve& curve);

struct PointErrors {
  double mu = 0, K = 0, omega = 0, speed = 0;  // relative
  double mu_check = 0;                          // mu on the check grid
  int check_N = 0;
  double largest() const;
};
// A critical point (converged on grid): the same on its check grid. Throws SolveError.
PointErrors estimate_point_errors(const PdeProblem& problem, const Grid& grid, const NeutralPoint& np, int mu_index);

}  // namespace nc
