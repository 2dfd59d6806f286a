// The fully developed base state of Wang, Jackson & Sundaresan (1997), section 3.
#include <gtest/gtest.h>

#include <cmath>

#include "base_fixture.hpp"

using namespace nc;
using namespace nc::granular;
using nc::testing::granular_params;
using nc::testing::summary_value;

namespace {
const GranularChannel problem;

BaseState solve(double nubar, double width, double e_w, const Grid& grid) {
  const BaseSystem s(problem, grid);
  return solve_base_state(s, granular_params(nubar, width, e_w));
}
}  // namespace

// Exact identities: f1(nu0) T0 = 1 (eq. 20 integrated), the y-momentum (12) and continuity
// (10) rows vanish identically on the base state, the constraint (22a) holds, the state is even.
TEST(GranularBaseState, ExactIdentities) {
  const BaseSystem s(problem, make_chebyshev_grid(48));
  const BaseState st = solve_base_state(s, granular_params(0.15, 33.3, 0.5));
  const auto jets = s.full_state(st.x, st.p);
  double mass = 0;
  for (int i = 0; i <= 48; ++i) {
    const auto c = closures(st.p.data(), jets[i][kNu]);
    EXPECT_NEAR(c.f1.v * jets[i][kT].v, 1.0, 1e-14);
    std::vector<double> r(4), qt(4, 0.0);
    problem.interior(st.p.data(), s.grid().y(i), jets[i].data(), qt.data(), r.data());
    EXPECT_NEAR(r[kV], 0.0, 1e-11) << "y-momentum at node " << i;
    EXPECT_NEAR(r[kNu], 0.0, 1e-15) << "continuity at node " << i;
    mass += s.grid().w(i) * jets[i][kNu].v;
  }
  EXPECT_NEAR(mass, 0.15, 1e-13);
  for (int i = 0; i <= 48; ++i) {
    EXPECT_NEAR(jets[i][kU].v, jets[48 - i][kU].v, 1e-9 * jets[24][kU].v);
    EXPECT_NEAR(jets[i][kNu].v, jets[48 - i][kNu].v, 1e-11);
  }
}

// The AD Jacobian against central differences of the residual.
TEST(GranularBaseState, JacobianMatchesFiniteDifferences) {
  const BaseSystem s(problem, make_chebyshev_grid(16));
  std::vector<double> p = granular_params(0.25, 20, 0.7);
  Eigen::VectorXd x = s.guess(p);
  x += 0.01 * Eigen::VectorXd::LinSpaced(x.size(), -1, 1);  // off the solution: every term matters
  Eigen::MatrixXd J, dfdp;
  ASSERT_TRUE(s.jacobian(x, p, J, &dfdp));
  Eigen::VectorXd fp, fm;
  for (int j = 0; j < x.size(); ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
    Eigen::VectorXd xp = x, xm = x;
    xp(j) += h;
    xm(j) -= h;
    s.residual(xp, p, fp);
    s.residual(xm, p, fm);
    const Eigen::VectorXd fd = (fp - fm) / (2 * h);
    EXPECT_LT((fd - J.col(j)).lpNorm<Eigen::Infinity>(), 1e-5 * std::max(1.0, fd.lpNorm<Eigen::Infinity>())) << "column " << j;
  }
  for (int k : {kWidth, kNubar, kEp, kEw, kPhi}) {
    std::vector<double> pp = p, pm = p;
    const double h = 1e-6 * std::max(1.0, p[k]);
    pp[k] += h;
    pm[k] -= h;
    s.residual(x, pp, fp);
    s.residual(x, pm, fm);
    const Eigen::VectorXd fd = (fp - fm) / (2 * h);
    EXPECT_LT((fd - dfdp.col(k)).lpNorm<Eigen::Infinity>(), 1e-5 * std::max(1.0, fd.lpNorm<Eigen::Infinity>())) << "parameter " << k;
  }
}

// Seeding fewer AD directions changes no number: the Jacobian alone (base unknowns seeded) and
// each dF/dp column alone (one direction) equal, bit for bit, the pass that seeds every base
// unknown and parameter at once (what jacobian(x, p, J, &dfdp) has always computed). Off the
// solution, so that every term of the residual contributes.
TEST(GranularBaseState, FewerSeedsGiveTheSameDerivativesBitForBit) {
  const BaseSystem s(problem, make_chebyshev_grid(24));
  std::vector<double> p = granular_params(0.25, 20, 0.7);
  Eigen::VectorXd x = s.guess(p);
  x += 0.01 * Eigen::VectorXd::LinSpaced(x.size(), -1, 1);
  Eigen::MatrixXd J_all, dfdp_all, J, col;
  ASSERT_TRUE(s.derivatives(x, p, &J_all, s.given_parameters(), &dfdp_all));
  ASSERT_TRUE(s.derivatives(x, p, &J, {}, nullptr));
  EXPECT_GT(J_all.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_EQ((J - J_all).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(s.given_parameters().size(), 7u);  // every parameter but A, the base unknown
  for (int k : s.given_parameters()) {
    ASSERT_TRUE(s.derivatives(x, p, nullptr, {k}, &col)) << "parameter " << k;
    EXPECT_GT(dfdp_all.col(k).cwiseAbs().maxCoeff(), 0.0) << "parameter " << k;
    EXPECT_EQ((col.col(k) - dfdp_all.col(k)).cwiseAbs().maxCoeff(), 0.0) << "parameter " << k;
  }
}

// Newton converges quadratically: from a residual of order 10 down to round-off, each step
// squares the residual up to a bounded constant (here below 10).
TEST(GranularBaseState, NewtonConvergesQuadratically) {
  const BaseState st = solve(0.15, 33.3, 0.5, make_chebyshev_grid(48));
  const auto& h = st.newton.residual_history;
  ASSERT_TRUE(st.newton.converged);
  int checked = 0;
  for (size_t k = 0; k + 1 < h.size(); ++k) {
    if (h[k] > 50.0 || h[k + 1] < 1e-9) continue;  // before the quadratic basin; at round-off
    EXPECT_LT(h[k + 1], 10.0 * h[k] * h[k]) << "step " << k << ": " << h[k] << " -> " << h[k + 1];
    ++checked;
  }
  EXPECT_GE(checked, 2);
}

// Resolution: A, ubar and the centre values at N, 1.5 N and 2 N (N = 48): the differences
// shrink, and N = 72 and 96 agree to 1e-6 relative. (At width 66 the dense core is steeper:
// N = 48 is good to about 1e-5 there, N = 72 to 1e-7; docs/accuracy.md.) Chebyshev against
// 6th-order finite differences at N = 400 agree to 1e-5 relative (fd error O(h^4) from the
// Simpson weights).
TEST(GranularBaseState, ConvergesInNAndMethodsAgree) {
  for (double width : {33.3, 66.0}) {
    const BaseSystem sa(problem, make_chebyshev_grid(48)), sb(problem, make_chebyshev_grid(72)), sc(problem, make_chebyshev_grid(96));
    const auto p = granular_params(0.15, width, 0.5);
    const BaseState a = solve_base_state(sa, p), b = solve_base_state(sb, p), c = solve_base_state(sc, p);
    for (const std::string name : {"A", "ubar", "u_center", "nu_center"}) {
      const double va = summary_value(sa, a, name), vb = summary_value(sb, b, name), vc = summary_value(sc, c, name);
      EXPECT_LT(std::abs(vb - vc), std::abs(va - vc) + 1e-12) << name << " width " << width;
      EXPECT_LT(std::abs(vb - vc), 1e-6 * std::abs(vc)) << name << " width " << width;
    }
    const BaseSystem sf(problem, make_fd_grid(400, 6));
    const BaseState f = solve_base_state(sf, p);
    for (const std::string name : {"A", "ubar", "u_center", "nu_center"})
      EXPECT_NEAR(summary_value(sf, f, name), summary_value(sc, c, name), 1e-5 * std::abs(summary_value(sc, c, name))) << name;
  }
}

// Section 3 of the paper, figures 2-4. Values read off figures: tolerance 10%.
TEST(GranularBaseState, PaperStatements) {
  const Grid g = make_chebyshev_grid(48);
  const BaseSystem s(problem, g);
  for (double e_w : {0.5, 0.97}) {
    const BaseState st = solve_base_state(s, granular_params(0.15, 33.3, e_w));
    const auto q = nodal_fields(s, st);
    // Sink wall (0.5): T rises moving away from the wall; source wall (0.97): T falls. Compared
    // a tenth of the width in (Y = -0.4): with e_w = 0.97 the solution has a thin layer,
    // 0.03 of the width, where T first rises by under 1% (docs/validation.md), too thin to see
    // in the paper's figure.
    const double T_in = interpolate(g, Eigen::Map<const Eigen::VectorXd>(q[kT].data(), g.n_nodes()), -0.4);
    if (e_w == 0.5) EXPECT_GT(T_in, q[kT][0]);
    else EXPECT_LT(T_in, q[kT][0]);
    // Density highest at the centre, temperature lowest there.
    for (int i = 0; i <= 48; ++i) {
      EXPECT_LE(q[kNu][i], q[kNu][24]);
      EXPECT_GE(q[kT][i], q[kT][24]);
    }
  }
  auto u_at = [&](const BaseState& st, double Y) {
    return interpolate(g, st.x.segment(0, g.n_nodes()), Y);
  };
  const BaseState a = solve_base_state(s, granular_params(0.15, 33.3, 0.5));
  EXPECT_NEAR(u_at(a, 0.0), 6.5, 0.65);  // section 4: "approximately 6.5 on the centreline"
  const BaseState b = solve_base_state(s, granular_params(0.40, 33.3, 0.5));
  EXPECT_NEAR(nodal_fields(s, b)[kNu][24], 0.6, 0.06);  // "approaches 0.6"
  EXPECT_NEAR(u_at(b, 0.2), 4.4, 0.44);                  // section 4, point B
  const BaseState c = solve_base_state(s, granular_params(0.15, 66, 0.5));
  EXPECT_NEAR(u_at(c, 0.05), 12.2, 1.22);                // section 4, point C
}

// Issue 10, item 4: fine Chebyshev grids. The round-off floor of F grows like max |D2| |x|, i.e.
// like N^4 (measured max |F| at convergence: 6e-7 at N = 300, 9e-6 at N = 500, 1e-3 at 2000),
// above any absolute tolerance, so Newton recognises that floor by the backward error
// max |F_i| / (|J| |x|)_i (below 1e-11 and no longer contracting; measured 2e-16 to 9e-14 at
// convergence). N = 300 and 500 must then agree with
// N = 160 on every summary value: measured at most 5.8e-11 relative (e_w = 0.97, width 33.3,
// N = 500) over points A and C, both walls; asserted to 1e-9. Before the change every N >= 300
// failed ("line search failed, last residual 0.000000").
TEST(GranularBaseState, FineChebyshevGridsAgreeWithN160) {
  const BaseSystem ref_system(problem, make_chebyshev_grid(160));
  for (double width : {33.3, 66.0})
    for (double e_w : {0.5, 0.97}) {
      const auto p = granular_params(0.15, width, e_w);
      const BaseState ref = solve_base_state(ref_system, p);
      for (int N : {300, 500}) {
        const BaseSystem s(problem, make_chebyshev_grid(N));
        const BaseState st = solve_base_state(s, p);
        ASSERT_TRUE(st.newton.converged);
        EXPECT_LT(st.newton.relative_residual, 1e-11) << "N = " << N;
        for (const auto& [name, value] : summarize(s, st)) {
          const double r = summary_value(ref_system, ref, name);
          EXPECT_LT(std::abs(value - r), 1e-9 * std::abs(r)) << name << " at N = " << N << ", width " << width << ", e_w " << e_w;
        }
      }
    }
}
