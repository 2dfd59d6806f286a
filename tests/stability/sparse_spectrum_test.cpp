// The sparse shift-invert path (UMFPACK + Arnoldi) on a fine finite-difference grid refines
// the rightmost modes of a coarse dense Chebyshev solve: at point A, 6th-order differences at
// N = 400 (class pencils of about 800) reproduce the converged Chebyshev N = 64 eigenvalues
// to 1e-6 relative (measured: 5.5e-6 at N = 300, below 1.1e-6 at N = 400).
#include <gtest/gtest.h>

#include <cmath>

#include "base_fixture.hpp"
#include "neutral/stability/sparse_spectrum.hpp"
#include "neutral/stability/stability_point.hpp"

using namespace nc;
using namespace nc::granular;

TEST(SparseSpectrum, FineFiniteDifferencesRefineTheCoarseDenseModes) {
  const GranularChannel problem;
  const auto p = nc::testing::granular_params(0.15, 33.3, 0.5);
  const StabilityPoint coarse(problem, make_chebyshev_grid(32), p);
  const StabilityPoint converged(problem, make_chebyshev_grid(64), p);
  const BaseSystem fine(problem, make_fd_grid(400, 6));
  const BaseState st = solve_base_state(fine, p);
  const Pencil full = linearize(fine, st);
  for (Symmetry s : {Symmetry::Symmetric, Symmetry::Antisymmetric}) {
    const double K = 0.68;
    const ClassPencil c = restrict_to_class(full, problem, 400, s);
    const Eigen::SparseMatrix<cd> A = c.pencil.L(K).sparseView(), B = c.pencil.B.cast<cd>().sparseView();
    std::vector<cd> shifts;
    for (const auto& m : coarse.dispersion().modes(K, s, 3)) shifts.push_back(m.omega);
    ASSERT_EQ(shifts.size(), 3u);
    const auto found = eigen_near_shifts(A, B, shifts, 3, 40);
    const auto exact = converged.dispersion().modes(K, s, 3);
    for (const auto& e : exact) {
      double nearest = HUGE_VAL;
      for (const auto& f : found) nearest = std::min(nearest, std::abs(f.omega - e.omega));
      EXPECT_LT(nearest, 1e-6 * std::abs(e.omega)) << symmetry_code(s) << " " << e.omega;
    }
  }
}
