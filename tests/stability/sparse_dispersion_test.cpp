// Finite differences above kSparseFrom go through sparse matrices (issue 10, item 4): the base
// Newton by UMFPACK, the dispersion relation by refining the modes of fd N = kShiftN with one
// sparse LU each (sparse_dispersion.hpp). Its matrices are those of the dense path, entry by
// entry; its modes agree with the converged Chebyshev ones within their own error estimates.
#include <gtest/gtest.h>

#include <cmath>

#include "base_fixture.hpp"
#include "neutral/core/work_counters.hpp"
#include "neutral/stability/sparse_pencil.hpp"
#include "neutral/stability/stability_point.hpp"

using namespace nc;
using namespace nc::granular;

namespace {
const GranularChannel problem;
const std::vector<double> kPointA = nc::testing::granular_params(0.15, 33.3, 0.5);

double max_abs_difference(const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b) { return (a - b).cwiseAbs().maxCoeff(); }
}  // namespace

// The sparse Jacobian and class pencils hold the dense ones' entries: the same products of the
// same AD coefficients and stencil weights (measured: equal to the last bit; asserted to 1e-14
// of the largest entry, as summation order may differ).
TEST(SparseFd, JacobianAndClassPencilsAreTheDenseOnes) {
  const int N = kSparseFrom + 2;
  const BaseSystem s(problem, make_fd_grid(N, 4));
  ASSERT_TRUE(s.prefers_sparse());
  const BaseState st = solve_base_state(s, kPointA);
  Eigen::MatrixXd J;
  Eigen::SparseMatrix<double> Js;
  ASSERT_TRUE(s.jacobian(st.x, st.p, J));
  ASSERT_TRUE(s.sparse_jacobian(st.x, st.p, Js));
  const double scale = J.cwiseAbs().maxCoeff();
  EXPECT_LE((J - Eigen::MatrixXd(Js)).cwiseAbs().maxCoeff(), 1e-14 * scale);
  const NodeLinearization nodes = linearize_nodes(s, st, 0, N / 2);
  const auto stencil = stencils(s.grid());
  for (Symmetry sym : {Symmetry::Symmetric, Symmetry::Antisymmetric}) {
    const ClassPencil dense = build_class_pencil(nodes, problem, s.grid(), sym);
    const SparseClassPencil sparse = build_sparse_class_pencil(nodes, problem, s.grid(), stencil, sym);
    const double L = dense.pencil.L0.cwiseAbs().maxCoeff();
    EXPECT_LE(max_abs_difference(dense.pencil.L0, Eigen::MatrixXcd(sparse.L0)), 1e-14 * L);
    EXPECT_LE(max_abs_difference(dense.pencil.L1, Eigen::MatrixXcd(sparse.L1)), 1e-14 * L);
    EXPECT_LE(max_abs_difference(dense.pencil.L2, Eigen::MatrixXcd(sparse.L2)), 1e-14 * L);
    EXPECT_LE(max_abs_difference(dense.pencil.B.cast<cd>(), Eigen::MatrixXcd(sparse.B)), 1e-14 * L);
    EXPECT_EQ((dense.expand - Eigen::MatrixXd(sparse.expand)).cwiseAbs().maxCoeff(), 0.0);
  }
}

// At N = 2000 (the top of discretization.N) the base state converges by the sparse Newton, and
// its summary values approach Chebyshev N = 160's at fd's rate. Measured differences (4th order,
// point A, e_w 0.5): A 4.3e-9, ubar 1.0e-8 relative (at N = 1000: 7e-8, 1.6e-7: O(h^4)).
TEST(SparseFd, BaseStateAtN2000ConvergesToChebyshev) {
  const BaseSystem fd(problem, make_fd_grid(2000, 4)), cheb(problem, make_chebyshev_grid(160));
  const BaseState a = solve_base_state(fd, kPointA), b = solve_base_state(cheb, kPointA);
  EXPECT_TRUE(a.newton.converged);
  for (const std::string name : {"A", "ubar"}) {
    const double v = nc::testing::summary_value(fd, a, name), w = nc::testing::summary_value(cheb, b, name);
    EXPECT_LT(std::abs(v - w), 1e-7 * std::abs(w)) << name;
  }
}

// The dominant modes of point A (S, K = 0.68) and C's antisymmetric one (K = 3.97) at fd N = 1000
// through the sparse path, against Chebyshev N = 96 (converged to 1e-9, docs/accuracy.md): each
// found, confirmed, and within its own error estimate, the estimate within a factor 100 of the
// true error. No dense spectrum of N = 1000 is formed: the dense ones are of the shift grid.
TEST(SparseFd, ModesAtN1000AgreeWithChebyshevWithinTheirErrors) {
  struct Case {
    double nubar, width, K;
    Symmetry s;
  };
  for (const Case c : {Case{0.15, 33.3, 0.68, Symmetry::Symmetric}, Case{0.15, 66, 3.97, Symmetry::Antisymmetric}}) {
    SCOPED_TRACE(c.width);
    const auto p = nc::testing::granular_params(c.nubar, c.width, 0.5);
    const StabilityPoint fd(problem, make_fd_grid(1000, 4), p, true);
    ASSERT_TRUE(fd.dispersion().is_sparse());
    const StabilityPoint cheb(problem, make_chebyshev_grid(96), p);
    const long dense0 = work_counters().dense_spectra, lus0 = work_counters().sparse_lus;
    const auto found = fd.dispersion().modes(c.K, c.s, 1);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_GT(work_counters().sparse_lus - lus0, 0);
    EXPECT_LE(work_counters().dense_spectra - dense0, 1);  // the shift grid's
    const Mode exact = cheb.dispersion().modes(c.K, c.s, 1).at(0);
    const Mode& m = found[0];
    EXPECT_TRUE(m.confirmed);
    const double true_error = std::abs(m.omega - exact.omega) / std::abs(exact.omega);
    EXPECT_LE(true_error, m.error) << m.omega << " against " << exact.omega;
    EXPECT_LE(m.error, 100 * std::max(true_error, 1e-14)) << m.omega << " against " << exact.omega;
  }
}
