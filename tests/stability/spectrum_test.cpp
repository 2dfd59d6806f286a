// The eigenpair nearest a shift by shift-invert iteration against the dense QZ's nearest.
#include <gtest/gtest.h>

#include <cmath>

#include "base_fixture.hpp"
#include "neutral/stability/dispersion.hpp"
#include "neutral/stability/stability_point.hpp"

using namespace nc;
using nc::testing::granular_params;

namespace {
const granular::GranularChannel problem;

// |psi^H (A - omega B)| and |(A - omega B) phi| relative to |A|: the vectors' own residuals.
double residual(const Eigen::MatrixXcd& A, const Eigen::MatrixXcd& B, const Eigenpair& e) {
  const double scale = A.norm();
  return std::max((A * e.right - e.omega * (B * e.right)).norm(),
                  (e.left.adjoint() * A - e.omega * (e.left.adjoint() * B)).norm()) / scale;
}
}  // namespace

// Point C of figure 6 (0.15, 66), N = 48, both classes, at K = 0.7 and 4: the three least
// stable physical modes and a spurious one, each from a shift 1e-3 relative off the QZ
// eigenvalue (a coarse grid's value, as the tracer's audits hand over): the same eigenvalue as
// QZ's nearest to 1e-10 relative, and right and left vectors with residuals below 1e-10.
TEST(Spectrum, EigenpairNearAShiftIsTheQZsNearest) {
  const StabilityPoint pt(problem, make_chebyshev_grid(48), granular_params(0.15, 66, 0.5));
  const DispersionRelation& d = pt.dispersion();
  int checked = 0;
  for (Symmetry s : {Symmetry::Symmetric, Symmetry::Antisymmetric}) {
    const Pencil& P = d.pencil(s).pencil;
    for (double K : {0.7, 4.0}) {
      const Eigen::MatrixXcd A = P.L(K), B = P.B.cast<cd>();
      const auto raw = generalized_eigen(A, B, false, false);
      const auto physical = d.modes(K, s, 3);
      std::vector<cd> targets;
      for (const Mode& m : physical) targets.push_back(m.omega);
      // the first raw eigenvalue that is not among the physical ones: a spurious or unresolved mode
      for (const auto& e : raw) {
        bool known = false;
        for (cd t : targets) known = known || std::abs(t - e.omega) < 1e-8 * std::abs(t);
        if (!known) {
          targets.push_back(e.omega);
          break;
        }
      }
      for (size_t i = 0; i < targets.size(); ++i) {
        const cd sigma = targets[i] * cd(1 + 1e-3, 0);
        Eigenpair e;
        // The physical modes by the shift-invert iteration itself; the spurious one may sit in a
        // cluster where it does not settle, and the QZ then answers.
        if (i < physical.size())
          ASSERT_TRUE(eigenpair_near(A, B, sigma, e)) << symmetry_code(s) << " K " << K << " " << targets[i];
        else
          ASSERT_TRUE(nearest_eigenpair(P, K, sigma, e));
        const cd qz = nearest_eigenpair(raw, sigma).omega;
        EXPECT_LT(std::abs(e.omega - qz), 1e-10 * std::abs(qz)) << symmetry_code(s) << " K " << K << " " << e.omega << " vs " << qz;
        EXPECT_LT(residual(A, B, e), 1e-10) << symmetry_code(s) << " K " << K << " " << qz;
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 12);
}

// The screening eigenvalues come from the standard problem left once the wall rows' unknowns
// are eliminated (B is diagonal, zero at the wall rows): the same finite eigenvalues as the
// whole pencil's QZ. Point C of figure 6 (0.15, 66) and point A
// (0.28, 55), N = 48, both classes, six K from 0.05 to 8: as many finite eigenvalues, and each
// of the eight least stable within 1e-8 relative of the QZ's (measured: 7.6e-10 at worst over
// figure 6's scan at (0.25, 49)), both within 1e-8 of the shift-invert refinement.
TEST(Spectrum, ScreeningEigenvaluesAreTheWholePencils) {
  int compared = 0;
  for (const auto& [nubar, width] : {std::pair{0.15, 66.0}, std::pair{0.28, 55.0}}) {
    const StabilityPoint pt(problem, make_chebyshev_grid(48), granular_params(nubar, width, 0.5));
    for (Symmetry s : {Symmetry::Symmetric, Symmetry::Antisymmetric}) {
      const Pencil& P = pt.dispersion().pencil(s).pencil;
      for (double K : {0.05, 0.3, 1.0, 2.5, 5.0, 8.0}) {
        const Eigen::MatrixXcd A = P.L(K), B = P.B.cast<cd>();
        const auto reduced = screening_eigenvalues(A, B);
        const auto qz = generalized_eigen(A, B, false, false);
        ASSERT_EQ(reduced.size(), qz.size()) << symmetry_code(s) << " K " << K;
        for (size_t i = 0; i < 8; ++i) {
          const cd w = reduced[i].omega;
          const cd q = nearest_eigenpair(qz, w).omega;
          EXPECT_LT(std::abs(w - q), 1e-8 * std::max(1.0, std::abs(q))) << symmetry_code(s) << " K " << K << " " << w << " vs " << q;
          Eigenpair e;
          if (eigenpair_near(A, B, w, e, 1e-12, 20))
            EXPECT_LT(std::abs(w - e.omega), 1e-8 * std::max(1.0, std::abs(e.omega))) << symmetry_code(s) << " K " << K;
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 2 * 2 * 6 * 8);
}
