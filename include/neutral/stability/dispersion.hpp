#pragma once
// DispersionRelation: the physical eigenvalues Omega(K) of one parameter point, by symmetry
// class. It owns the rejection of spurious modes: the spectrum is computed on two grids, N and
// N2 (about 1.5 N), and with each of the problem's wall-row variants at N; an eigenvalue is
// kept only if every other computation has one within match_tolerance * |Omega| + 1e-10.
// Modes that move with N or with the wall-row choice are discretisation artefacts
// (unresolved or spurious wall modes); the physical ones converge and do not depend on it.
//
// Three verdicts (issue 10, item 3): confirmed (every check within match_tolerance), spurious
// (some check has no eigenvalue within kSpuriousDistance = 10% of |Omega|: the mode moves at
// O(1) with N or with the wall row, which no converging mode does), and unconfirmed (between
// the two: a physical mode the grid may resolve only roughly, or a spurious one moving slowly).
// By default unconfirmed modes are dropped, as before; with keep_unconfirmed they are kept,
// flagged (Mode::confirmed = false) and carry the distance as their error, so that a coarse
// grid can no longer lose the dominant mode without a word.
#include <memory>
#include <vector>

#include "neutral/base/base_state.hpp"
#include "neutral/stability/pencil.hpp"
#include "neutral/stability/spectrum.hpp"

namespace nc {

class SparseDispersion;

struct Mode {
  cd omega;
  Symmetry symmetry;
  double K;
  Eigen::VectorXcd q;     // right eigenvector on the whole grid (fine grid N), if asked
  Eigen::VectorXcd left;  // left eigenvector in the class (fine grid N), if asked
  // Estimated relative error of omega, |Omega_N - Omega| / |Omega|: the largest distance to the
  // checks (grid 1.5 N, other wall rows) times mode_error_factor(grid), at least the round-off
  // floor eigenvalue_floor(N). growth and frequency are good to error * |omega| (absolute).
  double error = 0;
  bool confirmed = true;  // false: kept although the checks reproduce it only to 10% (see above)
  double growth() const { return omega.real(); }
  double frequency() const { return omega.imag(); }
  double speed() const { return -omega.imag() / K; }
};

class DispersionRelation {
 public:
  // base and check are the same parameter point solved on the grids N and N2.
  DispersionRelation(const BaseSystem& base, const BaseState& state, const BaseSystem& check, const BaseState& check_state,
                     double match_tolerance = 1e-4, bool keep_unconfirmed = false, bool screening = false);

  // The n least stable physical modes of a class at K, by decreasing growth. If `unresolved`
  // is given, a growing mode above every accepted one that no check proves spurious (the
  // checks reproduce it to within kSpuriousDistance, not to the tolerance) and that the
  // relation drops is stored there when it grows faster than the one already stored
  // (initialise its omega to -inf); unresolved_mode_error is the caller's refusal.
  // Spurious modes are always dropped; unconfirmed ones unless keep_unconfirmed.
  std::vector<Mode> modes(double K, Symmetry s, int n, bool vectors = false, Mode* unresolved = nullptr) const;
  // The eigenvalue nearest sigma of class s at K on the check grid (1.5 N), by shift-invert.
  cd check_eigenvalue(double K, Symmetry s, cd sigma) const;
  // The same on the main grid (N).
  cd eigenvalue_near(double K, Symmetry s, cd sigma) const;
  // Every finite eigenvalue on the main grid, unfiltered (for diagnostics and tests).
  std::vector<Eigenpair> raw(double K, Symmetry s, bool vectors = false) const;
  // dOmega/dK of an eigenpair of class s at K from its left and right eigenvectors:
  // psi^H L_K phi / psi^H B phi.
  cd d_omega_dK(double K, Symmetry s, const Eigenpair& e) const;

  const BaseSystem& base() const { return base_; }
  const BaseState& state() const { return state_; }
  // The dense class pencil; on a uses_sparse grid there is none (std::logic_error), nor a full
  // spectrum (raw throws std::runtime_error): modes, eigenvalue_near, check_eigenvalue and
  // d_omega_dK are what the sparse path offers (sparse_dispersion.hpp).
  const ClassPencil& pencil(Symmetry s) const;
  // The same on the check grid (1.5 N; dense only, std::logic_error on a uses_sparse grid).
  const ClassPencil& check_pencil(Symmetry s) const;
  bool is_sparse() const { return sparse_ != nullptr; }

 private:
  const BaseSystem& base_;
  BaseState state_;
  std::shared_ptr<const SparseDispersion> sparse_;
  ClassPencil sym_, anti_;
  std::vector<ClassPencil> sym_checks_, anti_checks_;
  double tol_;
  bool keep_unconfirmed_ = false;
  bool screening_ = false;  // spectra without vectors by screening_eigenvalues (spectrum.hpp)
};

// The verdict on an eigenvalue omega of class s at K from its largest relative distance `worst`
// to the checks (the three verdicts above): true and the mode in *out if it is kept; a rejected
// growing mode that no check proves spurious goes to *unresolved as modes() describes (first:
// no mode kept yet at this K).
bool judge_mode(cd omega, Symmetry s, double K, double worst, double match_tolerance, bool keep_unconfirmed,
                const Grid& grid, bool first, Mode* unresolved, Mode& out);

// The refusal where the growing mode judge_mode put in `unresolved` grows faster than every
// resolved one (top, their largest growth; -inf: none): an answer would rest on a mode the
// grid dropped. Names the mode and the grid, and asks for a larger N.
SolveError unresolved_mode_error(const Mode& unresolved, const Grid& grid, double top);

// The eigenpair of `pairs` whose eigenvalue is nearest `target`; throws if there is none.
const Eigenpair& nearest_eigenpair(const std::vector<Eigenpair>& pairs, cd target);
// The eigenpair of P at K nearest sigma, with both vectors: shift-invert iteration (one LU), and
// the dense QZ only where that does not settle. False if P has no finite eigenvalue.
bool nearest_eigenpair(const Pencil& P, double K, cd sigma, Eigenpair& out);

// dOmega/dK of an eigenpair of P at K from its left and right eigenvectors: psi^H L_K phi / psi^H B phi.
cd d_omega_dK(const Pencil& P, double K, const Eigenpair& e);

// The even N2 used for the spurious-mode check of grid N: round(1.5 N) made even.
int check_resolution(int N);

// A distance to a check farther than this fraction of |Omega| proves a mode spurious.
constexpr double kSpuriousDistance = 0.1;


}  // namespace nc
