// The linear operator L(K), B from automatic differentiation of the granular residual, against
// the base-state Jacobian and against finite differences of the nonlinear residual; the
// symmetry split against one unsplit solve.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "base_fixture.hpp"
#include "neutral/stability/pencil.hpp"
#include "neutral/stability/spectrum.hpp"

using namespace nc;
using namespace nc::granular;

namespace {
const GranularChannel problem;

struct Fixture {
  BaseSystem system{problem, make_chebyshev_grid(24)};
  BaseState state = solve_base_state(system, nc::testing::granular_params(0.2, 30, 0.7));
  Pencil pencil = linearize(system, state);
};
}  // namespace

// The base Jacobian's u0 columns in the x-momentum and energy rows are L(0)'s u columns in the
// same rows: one residual, two uses (u enters the base state unchanged, so no chain rule).
TEST(Pencil, ZeroWavenumberMatchesTheBaseJacobian) {
  Fixture f;
  Eigen::MatrixXd J;
  f.system.jacobian(f.state.x, f.state.p, J);
  const int n = f.system.grid().n_nodes();
  const Eigen::MatrixXcd L0 = f.pencil.L(0.0);
  for (int k = 0; k < 2; ++k) {
    const int row = problem.base_rows()[k];
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        EXPECT_NEAR(L0(row * n + i, kU * n + j).real(), J(k * n + i, j), 1e-10 * (1 + std::abs(J(k * n + i, j))));
  }
  EXPECT_LT(L0.imag().cwiseAbs().maxCoeff(), 1e-14);
}

// (r(base + eps d) - r(base - eps d)) / (2 eps) with d = Re(q exp(i K X)), d_tau = Re(s q exp(iKX))
// at three X, against Re([(L(K) - s B) q] exp(i K X)), for a random complex q and s.
TEST(Pencil, MatchesFiniteDifferencesOfTheNonlinearResidual) {
  Fixture f;
  const Grid& g = f.system.grid();
  const int n = g.n_nodes(), nf = problem.n_fields();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  Eigen::VectorXcd q(nf * n);
  for (int k = 0; k < q.size(); ++k) q(k) = cd(U(rng), U(rng));
  const cd s(0.3, -1.7);
  const double K = 0.7, eps = 1e-6;
  const Eigen::VectorXcd Lq = f.pencil.L(K) * q - s * (f.pencil.B.cast<cd>() * q);
  const auto base = f.system.full_state(f.state.x, f.state.p);
  std::vector<Eigen::VectorXcd> dq(nf), d2q(nf);
  for (int fi = 0; fi < nf; ++fi) {
    dq[fi] = g.D1.cast<cd>() * q.segment(fi * n, n);
    d2q[fi] = g.D2.cast<cd>() * q.segment(fi * n, n);
  }
  const cd I(0, 1);
  for (double X : {0.0, 0.3, 1.1}) {
    const cd e = std::exp(I * K * X);
    for (int i = 0; i < n; ++i) {
      auto residual = [&](double sign, std::vector<double>& r) {
        std::vector<Jet<double>> jets(nf);
        std::vector<double> qt(nf);
        for (int fi = 0; fi < nf; ++fi) {
          const cd v = q(fi * n + i) * e, y = dq[fi](i) * e, yy = d2q[fi](i) * e;
          const double a = sign * eps;
          jets[fi] = base[i][fi];
          jets[fi].v += a * v.real();
          jets[fi].x += a * (I * K * v).real();
          jets[fi].y += a * y.real();
          jets[fi].xx += a * (-K * K * v).real();
          jets[fi].xy += a * (I * K * y).real();
          jets[fi].yy += a * yy.real();
          qt[fi] = a * (s * v).real();
        }
        r.assign(nf, 0.0);
        std::vector<double> rw(nf, 0.0);
        problem.interior(f.state.p.data(), g.y(i), jets.data(), qt.data(), r.data());
        if (i == 0 || i == g.N) {
          problem.wall(i == 0 ? -1 : 1, f.state.p.data(), jets.data(), rw.data());
          for (int row : problem.wall_rows()) r[row] = rw[row];
        }
      };
      std::vector<double> rp, rm;
      residual(+1, rp);
      residual(-1, rm);
      for (int row = 0; row < nf; ++row) {
        const double fd = (rp[row] - rm[row]) / (2 * eps);
        const double lin = (Lq(row * n + i) * e).real();
        EXPECT_NEAR(fd, lin, 1e-5 * (1 + std::abs(lin))) << "row " << row << " node " << i << " X " << X;
      }
    }
  }
}

// The two symmetry classes together hold the spectrum of one unsplit solve.
TEST(Pencil, SymmetryClassesReproduceTheUnsplitSpectrum) {
  Fixture f;
  const double K = 1.3;
  const auto full = generalized_eigen(f.pencil.L(K), f.pencil.B.cast<cd>(), false, false);
  std::vector<cd> split;
  for (Symmetry s : {Symmetry::Symmetric, Symmetry::Antisymmetric}) {
    const ClassPencil c = restrict_to_class(f.pencil, problem, f.system.grid().N, s);
    for (const auto& e : generalized_eigen(c.pencil.L(K), c.pencil.B.cast<cd>(), false, false)) split.push_back(e.omega);
  }
  ASSERT_EQ(split.size(), full.size());
  for (size_t k = 0; k < 20; ++k) {
    double nearest = HUGE_VAL;
    for (const cd& w : split) nearest = std::min(nearest, std::abs(w - full[k].omega));
    EXPECT_LT(nearest, 1e-8 * std::max(1.0, std::abs(full[k].omega))) << full[k].omega;
  }
}

// The class pencil built from the node coefficients (what the PencilCache stores) equals the
// restriction of the full pencil entry by entry, in both classes and on both grids' parities of
// N/2, for the half-grid assembly (first_node = N/2) and the whole one.
TEST(Pencil, ClassPencilFromNodeCoefficientsEqualsTheRestrictedFullPencil) {
  for (int N : {24, 26}) {
    const BaseSystem system(problem, make_chebyshev_grid(N));
    const BaseState state = solve_base_state(system, nc::testing::granular_params(0.2, 30, 0.7));
    // Both wall-row variants: DispersionRelation builds its check pencils this way too.
    for (int first : {0, N / 2})
    for (int variant : {0, 1}) {
      const Pencil full = linearize(system, state, variant, first);
      const NodeLinearization nodes = linearize_nodes(system, state, variant, first);
      for (Symmetry s : {Symmetry::Symmetric, Symmetry::Antisymmetric}) {
        const ClassPencil a = restrict_to_class(full, problem, N, s), b = build_class_pencil(nodes, problem, system.grid(), s);
        ASSERT_EQ(a.pencil.size(), b.pencil.size());
        EXPECT_GT(a.pencil.L0.cwiseAbs().maxCoeff(), 1.0);  // a pencil, not zeros
        EXPECT_EQ((a.pencil.L0 - b.pencil.L0).cwiseAbs().maxCoeff(), 0.0) << "N = " << N << ", first node " << first << ", variant " << variant;
        EXPECT_EQ((a.pencil.L1 - b.pencil.L1).cwiseAbs().maxCoeff(), 0.0);
        EXPECT_EQ((a.pencil.L2 - b.pencil.L2).cwiseAbs().maxCoeff(), 0.0);
        EXPECT_EQ((a.pencil.B - b.pencil.B).cwiseAbs().maxCoeff(), 0.0);
        EXPECT_EQ((a.expand - b.expand).cwiseAbs().maxCoeff(), 0.0);
        EXPECT_EQ((a.restrict_rows - b.restrict_rows).cwiseAbs().maxCoeff(), 0.0);
      }
    }
  }
}
