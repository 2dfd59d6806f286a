#pragma once
// The dispersion relation of a grid where uses_sparse(grid) (fd above kSparseFrom): no dense
// spectrum of the grid is formed. The candidates are the spectrum of the same method on a
// coarse grid (fd of the same order at kShiftN, dense QZ, base state interpolated and
// re-converged there); each is refined to the nearest eigenvalue of the sparse class pencil by
// inverse iteration on one sparse LU (UMFPACK), and judged as the dense path judges it
// (judge_mode, dispersion.hpp): by its distance to the nearest eigenvalue of the check grid
// (1.5 N) and of the other wall-row variants, each again one sparse LU. Cost per K and class:
// one dense QZ of the coarse grid and about (2 + variants) sparse LUs per candidate, linear in
// N; memory linear in N.
//
// What it cannot see: a mode of the fine grid that has no eigenvalue of the coarse grid near it
// (it refines to the nearest one instead). The physical modes converge from far below kShiftN
// (docs/accuracy.md: fd 4 at N = 64 has the dominant modes within 1e-3), so it loses none of
// those; the candidates are taken by decreasing coarse growth until n are kept.
#include <memory>
#include <vector>

#include "neutral/stability/dispersion.hpp"
#include "neutral/stability/sparse_pencil.hpp"

namespace nc {

constexpr int kShiftN = 200;

class SparseDispersion {
 public:
  SparseDispersion(const BaseSystem& base, const BaseState& state, const BaseSystem& check, const BaseState& check_state,
                   double match_tolerance, bool keep_unconfirmed);
  std::vector<Mode> modes(double K, Symmetry s, int n, bool vectors, Mode* unresolved) const;
  cd check_eigenvalue(double K, Symmetry s, cd sigma) const;
  cd eigenvalue_near(double K, Symmetry s, cd sigma) const;
  cd d_omega_dK(double K, Symmetry s, const Eigenpair& e) const;
  const SparseClassPencil& pencil(Symmetry s) const { return s == Symmetry::Symmetric ? sym_ : anti_; }

 private:
  const BaseSystem& base_;
  std::unique_ptr<BaseSystem> coarse_;
  ClassPencil coarse_sym_, coarse_anti_;
  SparseClassPencil sym_, anti_;
  std::vector<SparseClassPencil> sym_checks_, anti_checks_;
  double tol_;
  bool keep_unconfirmed_;
};

}  // namespace nc
