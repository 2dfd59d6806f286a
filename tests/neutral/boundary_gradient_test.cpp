// The gradient of the neutral boundary in the material and wall parameters (implicit function
// theorem on the bordered system, boundary_gradient.hpp) against central differences of
// neutral points re-solved at p +- h (Richardson: steps h and h/2, error O(h^4)).
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <random>
#include <set>

#include "base_fixture.hpp"
#include "neutral/core/parallel_cases.hpp"
#include "neutral/neutral/boundary_gradient.hpp"
#include "neutral/stability/long_wave.hpp"
#include "plane_poiseuille/plane_poiseuille.hpp"
#include "rayleigh_benard/rayleigh_benard.hpp"

using namespace nc;
using namespace nc::granular;
using nc::testing::granular_params;

namespace {
const GranularChannel problem;

// The critical mu of ns's branch with parameter k set to v, by the bordered Newton from the
// converged z (warm borders, the shared cache's warm base state).
double critical_mu(const NeutralSystem& at, const Eigen::Vector3d& z, int k, double v) {
  NeutralSystem ns = at;
  ns.set_parameter(k, v);
  const NeutralPoint np = ns.solve(z, 1e-11, 20);
  EXPECT_TRUE(np.converged) << np.message;
  return np.mu;
}

// d mu_c / d p_k by central differences with Richardson extrapolation.
double fd_derivative(const std::function<double(double)>& mu_of, double v, double h) {
  const double d1 = (mu_of(v + h) - mu_of(v - h)) / (2 * h);
  const double d2 = (mu_of(v + h / 2) - mu_of(v - h / 2)) / h;
  return (4 * d2 - d1) / 3;
}

struct Case {
  const char* name;
  double nubar, width, K, e_w;
  Symmetry s;
  int N;
  double dwidth_de_p, dwidth_de_w;  // the expected values (stored answer; the differences check them)
};

// Solves the case's critical point, then checks the gradient in every material and wall
// parameter against the differences; prints both (the docs quote them).
void check_gradient(const Case& c) {
  const Grid g = make_chebyshev_grid(c.N);
  const auto p = granular_params(c.nubar, c.width, c.e_w);
  const NeutralPoint np0 = solve_critical_point(problem, g, p, kWidth, c.K, &c.s);
  ASSERT_TRUE(np0.converged) << np0.message;
  ASSERT_EQ(np0.symmetry, c.s);
  // A system on a shared cache with the converged borders.
  auto cache = std::make_shared<PencilCache>(problem, g);
  NeutralSystem ns(cache, np0.p, kWidth, c.s);
  {
    const Pencil& P = cache->class_pencil(np0.p, c.s).pencil;
    const auto raw = generalized_eigen(P.L(np0.K), P.B.cast<cd>(), true, true);
    const Eigenpair& e = nearest_eigenpair(raw, cd(0, np0.omega));
    ns.set_borders(e.right, e.left);
  }
  const Eigen::Vector3d z(np0.omega, np0.K, np0.mu);
  const std::vector<int> params = gradient_parameters(problem);
  ASSERT_EQ(params.size(), 5u);  // e_p, phi, alpha, nu_m, e_w
  const BoundaryGradient grad = finite_k_gradient(ns, z, params);
  ASSERT_TRUE(grad.converged) << grad.message;
  std::cout << c.name << ": width_c = " << std::setprecision(10) << np0.mu << ", K = " << np0.K << ", class "
            << symmetry_code(c.s) << ", N = " << c.N << "\n";
  const auto info = problem.parameters();
  for (size_t j = 0; j < params.size(); ++j) {
    const int k = params[j];
    const double h = 1e-3 * std::max(1.0, std::abs(np0.p[k]));
    const double fd = fd_derivative([&](double v) { return critical_mu(ns, z, k, v); }, np0.p[k], h);
    const double rel = std::abs(grad.dmu_dp[j] - fd) / std::abs(fd);
    std::cout << "  dwidth/d" << info[k].name << " = " << std::setprecision(10) << grad.dmu_dp[j] << "  (differences "
              << fd << ", relative " << std::setprecision(2) << rel << ")\n";
    EXPECT_LT(rel, 1e-5) << info[k].name;
    if (info[k].name == "e_p") EXPECT_NEAR(grad.dmu_dp[j], c.dwidth_de_p, 1e-6 * std::abs(c.dwidth_de_p));
    if (info[k].name == "e_w") EXPECT_NEAR(grad.dmu_dp[j], c.dwidth_de_w, 1e-6 * std::abs(c.dwidth_de_w));
  }
}
}  // namespace

// The matrix-free operator is the class pencil: R (L(K) - Omega B)_full E phi = (L(K) - Omega
// B)_class phi to round-off (1e-13 of the terms' size), for a random phi, at point A.
TEST(BoundaryGradient, ApplyOperatorIsTheClassPencil) {
  const Grid g = make_chebyshev_grid(32);
  PencilCache cache(problem, g);
  const auto p = granular_params(0.15, 33.3, 0.5);
  for (Symmetry s : {Symmetry::Symmetric, Symmetry::Antisymmetric}) {
    const ClassPencil& cp = cache.class_pencil(p, s);
    std::mt19937 rng(7);
    std::normal_distribution<double> n;
    Eigen::VectorXcd phi(cp.pencil.size());
    for (auto& x : phi) x = cd(n(rng), n(rng));
    const cd Omega(0.3, -2.1);
    const double K = 0.7;
    const Eigen::MatrixXcd M = cp.pencil.L(K) - Omega * cp.pencil.B.cast<cd>();
    const Eigen::VectorXcd want = M * phi;
    const BaseState& st = cache.at(p).state;
    const Eigen::VectorXcd full = apply_operator(cache.system(), st.x, st.p, Omega, K, cp.expand.cast<cd>() * phi, g.N / 2);
    const Eigen::VectorXcd got = cp.restrict_rows.cast<cd>() * full;
    const double scale = (M.cwiseAbs() * phi.cwiseAbs()).maxCoeff();
    EXPECT_LT((got - want).lpNorm<Eigen::Infinity>(), 1e-13 * scale) << symmetry_code(s);
  }
}

// The parameters are chosen from the YAML sections, not by name: the granular channel's five
// material and wall properties; plane Poiseuille flow has none (Re is its state), so its
// critical point has no gradient to take; Rayleigh-Benard has Pr.
TEST(BoundaryGradient, ParametersAreTheMaterialAndWallSections) {
  std::vector<std::string> names;
  for (int k : gradient_parameters(problem)) names.push_back(problem.parameters()[k].name);
  EXPECT_EQ(names, (std::vector<std::string>{"e_p", "phi", "alpha", "nu_m", "e_w"}));
  EXPECT_TRUE(gradient_parameters(poiseuille::PlanePoiseuille()).empty());
  const rayleigh_benard::RayleighBenard rb;
  ASSERT_EQ(gradient_parameters(rb).size(), 1u);
  EXPECT_EQ(rb.parameters()[gradient_parameters(rb)[0]].name, "Pr");
}

// Symmetric point: the S branch at nubar = 0.15 (point A's nubar), sink wall. Critical width
// 28.665166 at N = 40 (28.6652 at N = 64, docs/validation.md); measured dwidth/de_p = 304.0987,
// dwidth/de_w = 0.75223, the differences agreeing to 2e-8.
TEST(BoundaryGradient, SymmetricPointMatchesDifferences) {
  check_gradient({"S, nubar 0.15, e_w 0.5", 0.15, 28.7, 0.62, 0.5, Symmetry::Symmetric, 40, 304.0987382, 0.7522297896});
}

// Antisymmetric point: the A branch at nubar = 0.28 (between the switches 0.245 and 0.304),
// critical width 55.82979 at N = 48; measured dwidth/de_p = 525.7416, dwidth/de_w = -0.20299
// (a less dissipative wall lowers the A branch's width, raises the S branch's), differences
// agreeing to 2e-8.
TEST(BoundaryGradient, AntisymmetricPointMatchesDifferences) {
  check_gradient({"A, nubar 0.28, e_w 0.5", 0.28, 56.0, 4.95, 0.5, Symmetry::Antisymmetric, 48, 525.7416039, -0.2029896015});
}

// A point that is none of the paper's: e_w = 0.8, nubar = 0.17, critical width 31.278922 at
// N = 40; measured dwidth/de_p = 334.6855, dwidth/de_w = 2.08424, differences agreeing to 7e-8.
TEST(BoundaryGradient, PointOffThePapersMatchesDifferences) {
  check_gradient({"S, nubar 0.17, e_w 0.8", 0.17, 30.0, 0.6, 0.8, Symmetry::Symmetric, 40, 334.6854566, 2.084240252});
}

// Rayleigh-Benard between rigid plates: the onset is stationary, so Ra_c = 1707.762 does not
// depend on Pr (Chandrasekhar 1961, section 15): dRa_c/dPr = 0, here to 1e-9 of Ra_c / Pr. The
// derivative in Ra's own direction is checked by the differences too.
TEST(BoundaryGradient, RayleighBenardCriticalRaDoesNotMoveWithPrandtl) {
  using namespace nc::rayleigh_benard;
  const RayleighBenard rb;
  const Grid g = make_chebyshev_grid(32);
  const NeutralPoint np = solve_critical_point(rb, g, {1700.0, 1.0}, kRa, 3.1);
  ASSERT_TRUE(np.converged) << np.message;
  auto cache = std::make_shared<PencilCache>(rb, g);
  NeutralSystem ns(cache, np.p, kRa, np.symmetry);
  const Pencil& P = cache->class_pencil(np.p, np.symmetry).pencil;
  const auto raw = generalized_eigen(P.L(np.K), P.B.cast<cd>(), true, true);
  const Eigenpair& e = nearest_eigenpair(raw, cd(0, np.omega));
  ns.set_borders(e.right, e.left);
  const BoundaryGradient grad = finite_k_gradient(ns, Eigen::Vector3d(np.omega, np.K, np.mu), gradient_parameters(rb));
  ASSERT_TRUE(grad.converged) << grad.message;
  ASSERT_EQ(grad.dmu_dp.size(), 1u);
  std::cout << "dRa_c/dPr = " << grad.dmu_dp[0] << " at Ra_c = " << np.mu << "\n";
  EXPECT_LT(std::abs(grad.dmu_dp[0]), 1e-9 * np.mu);
}

namespace {
// The long-wave critical width (a2 = 0, the mass mode's K^2 growth coefficient) at p by the
// secant method from w0, each a2 from the expansion of the class pencil at a solved base state.
double long_wave_width(PencilCache& cache, std::vector<double> p, double w0, const Eigen::VectorXcd& q0) {
  auto a2 = [&](double w) {
    p[kWidth] = w;
    return long_wave_expansion(cache.class_pencil(p, Symmetry::Symmetric).pencil, 2, &q0).a2;
  };
  double w1 = w0, w2 = w0 * (1 + 1e-4), f1 = a2(w1), f2 = a2(w2);
  double best = w2, f_best = std::abs(f2);
  for (int it = 0; it < 30 && std::abs(w2 - w1) > 1e-11 * w2 && f2 != f1; ++it) {
    const double w3 = w2 - f2 * (w2 - w1) / (f2 - f1);
    w1 = w2, f1 = f2;
    w2 = w3, f2 = a2(w2);
    if (std::abs(f2) < f_best) best = w2, f_best = std::abs(f2);
  }
  // Settled at a2's round-off: 3e-12 at width 18 (N = 40), 1.5e-9 at width 35 (N = 64), where
  // the secant's last steps wander by 1e-9 relative in width.
  EXPECT_LT(f_best, 1e-8) << "secant on a2 did not settle";
  return best;
}

// The q0 of the long-wave branch neutral at p: of L0's null vectors (the mass mode's, and where
// the grid has one the sawtooth's, whose a2 is of another size), the one whose a2 is nearest 0.
Eigen::VectorXcd neutral_branch_q0(PencilCache& cache, const std::vector<double>& p) {
  const auto branches = long_wave_branches(cache.class_pencil(p, Symmetry::Symmetric).pencil, 2);
  const LongWaveExpansion* best = &branches[0];
  for (const auto& b : branches)
    if (std::abs(b.a2) < std::abs(best->a2)) best = &b;
  return best->q[0];
}

// d width / d p_k of the long-wave boundary through p (a2 = 0 near p[kWidth]) by differences
// (fd_derivative, step h) of a2 = 0 widths re-solved at p_k +- h on q0's branch, each from
// p[kWidth].
double long_wave_difference(PencilCache& cache, const std::vector<double>& p, int k, double h, const Eigen::VectorXcd& q0) {
  auto width_at = [&](double v) {
    auto q = p;
    q[k] = v;
    return long_wave_width(cache, q, p[kWidth], q0);
  };
  return fd_derivative(width_at, p[k], h);
}
}  // namespace

// A long-wave row: nubar = 0.40 (point B's nubar; figure 6 has the long-wave onset a2 = 0 at
// width 18.452 there, N = 64; 18.452390 at N = 40). The gradient -a2_p / a2_width against
// differences of a2 = 0 widths re-solved at p +- h; measured dwidth/de_p = 216.7497,
// dwidth/de_w = -2.56994, the differences agreeing to 3e-8.
// Checks the long-wave gradient at (nubar, width guess) against the differences; returns it.
// phi_step: the differences' step in phi' (times fd_step): the width feels phi' least.
// strand_q0: the gradient's q0 guess, as a gradient strand passes its last row's (default: the
// branch nearest a2 = 0 at the guess).
std::vector<double> check_long_wave(double nubar, double width, int N, double fd_step = 1e-3, double tolerance = 1e-5,
                                    double phi_step = 1, const Eigen::VectorXcd* strand_q0 = nullptr) {
  const Grid g = make_chebyshev_grid(N);
  PencilCache cache(problem, g);
  auto p = granular_params(nubar, width, 0.5);
  // The mass mode's branch: the one with a2 near 0 at the guess.
  const Eigen::VectorXcd q0 = neutral_branch_q0(cache, p);
  p[kWidth] = long_wave_width(cache, p, width, q0);
  const std::vector<int> params = gradient_parameters(problem);
  Eigen::VectorXcd guess = strand_q0 ? *strand_q0 : q0;
  const BoundaryGradient grad = long_wave_gradient(cache, p, kWidth, Symmetry::Symmetric, params, guess);
  EXPECT_TRUE(grad.converged) << grad.message;
  if (!grad.converged) return {};
  std::cout << "long wave, nubar " << nubar << ", e_w 0.5, N = " << N << ": width_c = " << std::setprecision(10)
            << p[kWidth] << ", |a2| = " << grad.residual << "\n";
  const auto info = problem.parameters();
  for (size_t j = 0; j < params.size(); ++j) {
    const int k = params[j];
    const double h = fd_step * std::max(1.0, std::abs(p[k])) * (k == kPhi ? phi_step : 1.0);
    const double fd = long_wave_difference(cache, p, k, h, q0);
    const double rel = std::abs(grad.dmu_dp[j] - fd) / std::abs(fd);
    std::cout << "  dwidth/d" << info[k].name << " = " << std::setprecision(10) << grad.dmu_dp[j] << "  (differences "
              << fd << ", relative " << std::setprecision(2) << rel << ")\n";
    EXPECT_LT(rel, tolerance) << info[k].name;
  }
  return grad.dmu_dp;
}

TEST(BoundaryGradient, LongWavePointMatchesDifferences) {
  const std::vector<double> d = check_long_wave(0.40, 18.45, 40);
  ASSERT_EQ(d.size(), 5u);
  EXPECT_NEAR(d[0], 216.7496941, 1e-6 * 216.7);   // e_p
  EXPECT_NEAR(d[4], -2.569941629, 1e-6 * 2.57);  // e_w
}

// The wide end of the long-wave branch, where a2's round-off weighs most (width 34.85 at
// nubar 0.3144, the first long-wave row after the A -> long-wave switch of figure 6, N = 64).
// Measured (gradient step 2e-3, differences 2e-3): e_p 1.7e-7, phi' 3.1e-6, alpha 7.3e-7,
// nu_m 7.1e-7, e_w 6e-7 relative. This is the floor here: a2 converges only to |a2| = 1.5e-9
// at this width (3e-12 at width 18), and dwidth/dphi' = 0.15298, the derivative the width
// feels least (d ln width / d ln phi' = 0.0026), moves by 5e-6 relative when the width it is
// taken at moves by 1e-9 (the secant's wander). With a secant that stopped on its step alone
// (not on its best |a2|), the differences were 1.5e-5 off in phi'.
TEST(BoundaryGradient, WideLongWavePointMatchesDifferences) {
  const std::vector<double> d = check_long_wave(0.3144402832, 34.85, 64, 2e-3, 1e-5, 10);
  ASSERT_EQ(d.size(), 5u);
  EXPECT_NEAR(d[0], 401.75, 1e-5 * 401.75);  // e_p
}

// The steep long-wave row just past figure 6's A -> long-wave switch at N = 32 (nubar 0.31,
// width 40.65; the branch falls 48.5 -> 40.7 over 0.003 in nubar). Session 6 found the
// gradient's dwidth/de_p = 610 there against 471 from differences of re-solved widths: the
// gradient's a2 derivatives were Richardson differences with a fixed step of 2e-3 relative,
// and a2 is far from linear over such steps there (at N = 40, h = 1e-3: da2/de_p 0.4% off,
// da2/dnubar 10%; LongWaveDerivative.GranularA2AgainstRichardson). The exact a2 derivatives
// agree with the differences of re-solved widths at h = 1e-5, which converge there; at that
// step the differences carry the secant's wander in width (1e-9 relative) over h: 1e-4 of the
// smallest derivatives (dwidth/dphi' ~ 0.1), the tolerance here.
TEST(BoundaryGradient, SteepLongWaveRowAfterTheSwitchMatchesDifferences) {
  const std::vector<double> d = check_long_wave(0.31, 40.65, 32, 1e-5, 1e-4);
  ASSERT_EQ(d.size(), 5u);
  EXPECT_NEAR(d[0], 471, 0.01 * 471);  // e_p: the differences' 471 (docs/validation.md), not 610
}

// Figure 6's long-wave row at nubar 0.3102895721 (N = 64, width 40.14979376): L0 has two null
// vectors, the mass mode's (c1 = 3.5919, a2 = 0 there) and the grid's sawtooth (c1 = 3.5949, a2
// = -0.045), whose w1 cross there. A gradient strand takes every other row, so its q0 came from
// the row at 0.3096696032, and by overlap it picked the sawtooth's branch: the row read
// dwidth/de_p = 287 and dwidth/dnubar = +1662 between neighbours' 475 / 461 and -1843 / -1645
// (found by the audit of issue 13, session 12). The row is neutral on its branch, so the
// gradient takes the branch whose a2 vanishes (LongWaveBranch::Neutral). Measured: e_p 467.644,
// the differences 467.6437 (4e-7). Near the crossing the width is smooth in the parameters only
// over small steps (degenerate perturbation theory: a2 carries the two branches' coupling over
// their w1 gap, here 0.003): differences with steps 1e-4 read e_p 551, with 1e-5 they agree,
// but carry the secant's wander (1e-9 in width) over the step, 3.4e-4 of dwidth/dphi' = 0.42
// and 7e-5 of alpha and e_w: the tolerance 5e-4, and e_p, the one this row had wrong, to 1e-5.
TEST(BoundaryGradient, LongWaveRowWhereTwoNullBranchesCrossMatchesDifferences) {
  const Grid g = make_chebyshev_grid(64);
  PencilCache cache(problem, g);
  const auto before = granular_params(0.3096696032, 41.29194949, 0.5);
  Eigen::VectorXcd q0;  // the strand's q0 after the row two before
  const BoundaryGradient first = long_wave_gradient(cache, before, kWidth, Symmetry::Symmetric, gradient_parameters(problem), q0);
  ASSERT_TRUE(first.converged) << first.message;
  const std::vector<double> d = check_long_wave(0.3102895721, 40.14979376, 64, 1e-5, 5e-4, 1, &q0);
  ASSERT_EQ(d.size(), 5u);
  EXPECT_NEAR(d[0], 467.644, 1e-5 * 467.644);  // e_p
}

namespace {
// Traces (from, to) at N = 32 from p, takes curve_gradients in nubar and every material and
// wall parameter, and checks every row against central differences (h = 1e-3 of the value) to
// 1e-5 relative: a finite-K row against its critical point re-solved at p +- h (critical_mu),
// a long-wave row against its a2 = 0 width re-solved at p +- h (long_wave_difference, on the
// branch neutral at the row: neutral_branch_q0). Returns the curve and prints the rows of each
// kind and the worst difference per parameter.
NeutralCurve check_trace_rows(const TraceOptions& o, const std::vector<double>& p) {
  const Grid g = make_chebyshev_grid(32);
  const NeutralCurve curve = trace_neutral_curve(problem, g, p, o);
  EXPECT_TRUE(curve.complete) << curve.message;
  std::vector<int> params = {kNubar};
  for (int k : gradient_parameters(problem)) params.push_back(k);
  const std::vector<BoundaryGradient> grads = curve_gradients(problem, g, p, kNubar, kWidth, curve, params);
  EXPECT_EQ(grads.size(), curve.points.size());
  if (grads.size() != curve.points.size()) return curve;
  auto cache = std::make_shared<PencilCache>(problem, g);
  std::vector<double> worst(params.size(), 0.0), worst_at(params.size(), NAN), worst_value(params.size(), NAN);
  int long_wave_rows = 0;
  for (size_t i = 0; i < curve.points.size(); ++i) {
    const CurvePoint& row = curve.points[i];
    auto q = p;
    q[kNubar] = row.along;
    q[kWidth] = row.mu;
    // The row's differences in parameter k with step h.
    std::function<double(int, double)> difference;
    if (row.long_wave) {
      ++long_wave_rows;
      const Eigen::VectorXcd q0 = neutral_branch_q0(*cache, q);
      difference = [&, q0](int k, double h) { return long_wave_difference(*cache, q, k, h, q0); };
    } else {
      auto ns = std::make_shared<NeutralSystem>(cache, q, kWidth, row.symmetry);
      const Pencil& P = cache->class_pencil(q, row.symmetry).pencil;
      const auto raw = generalized_eigen(P.L(row.K), P.B.cast<cd>(), true, true);
      const Eigenpair& e = nearest_eigenpair(raw, cd(0, row.omega));
      ns->set_borders(e.right, e.left);
      const Eigen::Vector3d z(row.omega, row.K, row.mu);
      difference = [&, ns, z](int k, double h) {
        return fd_derivative([&](double v) { return critical_mu(*ns, z, k, v); }, q[k], h);
      };
    }
    for (size_t j = 0; j < params.size(); ++j) {
      const int k = params[j];
      const double fd = difference(k, 1e-3 * std::abs(q[k]));
      const double rel = std::abs(grads[i].dmu_dp[j] - fd) / std::abs(fd);
      if (rel > worst[j]) worst[j] = rel, worst_at[j] = row.along, worst_value[j] = grads[i].dmu_dp[j];
      EXPECT_LT(rel, 1e-5) << "row " << i << (row.long_wave ? " (long wave)" : "") << " nubar " << row.along << ", "
                           << problem.parameters()[k].name << ": " << grads[i].dmu_dp[j] << " against " << fd;
    }
  }
  std::cout << curve.points.size() << " rows (" << curve.points.size() - long_wave_rows << " finite K, " << long_wave_rows
            << " long wave) x " << params.size() << " parameters; worst relative difference:";
  for (size_t j = 0; j < params.size(); ++j)
    std::cout << "\n  " << problem.parameters()[params[j]].name << " " << std::setprecision(2) << worst[j] << " (nubar "
              << std::setprecision(6) << worst_at[j] << ", dwidth/d" << problem.parameters()[params[j]].name << " "
              << worst_value[j] << ")";
  std::cout << std::endl;
  return curve;
}
}  // namespace

// Every row of a test trace (nubar 0.09 -> 0.11, S finite K, N = 32): curve_gradients (each row
// re-solved warm, the post-pass of the neutral_curve scene) against differences of the row's
// critical point re-solved at p +- h, for each parameter; and its slope d width / d nubar
// against the differences in nubar likewise. Measured: 12 rows, worst 7.5e-7 relative (7.4e-7
// with the rows in one strand, before the two), nearest the width minimum (nubar 0.1027, slope
// 0.00999: the relative measure is hardest there). The difference step is 1e-3 of the value: with 1e-3 absolute (1% of nubar) the
// differences' own O(h^4) remainder was 2.7e-5 of that small slope.
TEST(BoundaryGradient, EveryRowOfATraceMatchesDifferences) {
  const NeutralCurve curve =
      check_trace_rows(nc::testing::nubar_trace(0.09, 0.11, 15, 45, 0.02, 0.02, 20), granular_params(0.1, 30, 0.5));
  EXPECT_GE(curve.points.size(), 3u);
}

// Every row of a test trace through a branch switch, both switch rows included (one per
// branch): nubar 0.27 -> 0.30 at N = 32, where the A hump at K = 5.0 meets the one at K = 2.0
// at nubar 0.2910, width 57.95 (measured; figure 6 at N = 64 has its A -> long-wave switch at
// 0.3044, which N = 32 puts at 0.3039), as above. Measured: 7 rows on 2 branches, worst 4.4e-8
// relative (4.6e-8 with the rows in one strand). (The long-wave rows past 0.3039: the steep one in
// SteepLongWaveRowAfterTheSwitchMatchesDifferences, a trace of them from 0.315 in
// EveryLongWaveRowOfATraceMatchesDifferences.)
TEST(BoundaryGradient, EveryRowThroughASwitchMatchesDifferences) {
  const NeutralCurve curve =
      check_trace_rows(nc::testing::nubar_trace(0.27, 0.30, 30, 60, 0.04, 0.02, 20), granular_params(0.27, 45, 0.5));
  EXPECT_EQ(curve.switches.size(), 1u);
  std::set<int> branches;
  for (const auto& row : curve.points) branches.insert(row.branch);
  EXPECT_EQ(branches.size(), 2u);
  EXPECT_EQ(curve.points.size(), 7u);
}

// The rows' numbers do not depend on the threads they ran on (the files of a run must not:
// parallel_cases.hpp): curve_gradients on one thread and on two, bit for bit, on the trace of
// EveryRowOfATraceMatchesDifferences (9 rows, both strands).
TEST(BoundaryGradient, RowsAreTheSameOnOneThreadAndOnTwo) {
  const Grid g = make_chebyshev_grid(32);
  const auto p = granular_params(0.1, 30, 0.5);
  const NeutralCurve curve = trace_neutral_curve(problem, g, p, nc::testing::nubar_trace(0.09, 0.11, 15, 45, 0.02, 0.02, 20));
  ASSERT_TRUE(curve.complete) << curve.message;
  std::vector<int> params = {kNubar};
  for (int k : gradient_parameters(problem)) params.push_back(k);
  const int threads = case_threads();
  set_case_threads(1);
  const auto one = curve_gradients(problem, g, p, kNubar, kWidth, curve, params);
  set_case_threads(2);
  const auto two = curve_gradients(problem, g, p, kNubar, kWidth, curve, params);
  set_case_threads(threads);
  ASSERT_EQ(one.size(), curve.points.size());
  ASSERT_EQ(two.size(), one.size());
  for (size_t i = 0; i < one.size(); ++i)
    for (size_t j = 0; j < params.size(); ++j) EXPECT_EQ(one[i].dmu_dp[j], two[i].dmu_dp[j]) << "row " << i << ", " << j;
}

// The switch's movement from both branches' gradients: for two planes m1 = 50 + 300 (a - 0.25)
// + 4 p and m2 = 50 - 100 (a - 0.25) + 0.2 p (a = along), the switch m1 = m2 sits at
// a = 0.25 - 3.8 p / 400, so d a/dp = -0.0095 and d m/dp = 4 + 300 (-0.0095) = 1.15.
TEST(BoundaryGradient, SwitchMovesWhereBothBranchesStayEqual) {
  BoundaryGradient from, to;
  from.dmu_dp = {300.0, 4.0};
  to.dmu_dp = {-100.0, 0.2};
  const SwitchGradient s = switch_gradient(from, to);
  ASSERT_EQ(s.dalong_dp.size(), 1u);
  EXPECT_NEAR(s.dalong_dp[0], -0.0095, 1e-15);
  EXPECT_NEAR(s.dmu_dp[0], 1.15, 1e-13);
  // The other branch's plane gives the same width there.
  EXPECT_NEAR(to.dmu_dp[1] + to.dmu_dp[0] * s.dalong_dp[0], s.dmu_dp[0], 1e-13);
}

// Every row of a test trace of figure 6's long-wave branch (nubar 0.315 -> 0.6, N = 32, e_w
// 0.5, rows within 1e-3 of the curve): each row's curve_gradients against differences of its
// a2 = 0 width re-solved at p +- h (h = 1e-3 of the value) on the branch neutral at the row,
// for nubar and every parameter, to the 1e-5. A row of figure 6's long-wave branch at
// N = 64 (nubar 0.3103) had a wrong gradient that no test saw, since check_trace_rows skipped
// long-wave rows (LongWaveRowWhereTwoNullBranchesCrossMatchesDifferences). Measured: 35 rows,
// all long wave, width 34.34 -> 12.23, c1 2.63 -> -2.73 (through 0 near nubar 0.39); L0 has
// two null vectors at every row, the mass mode's and the grid sawtooth's (a2 -0.049 -> -0.008
// there, c1 3.02 -> 0.41, above the mass mode's at every row: no crossing). Worst relative
// difference: nubar 4.5e-8, e_p 2e-8, phi' 1.7e-6, alpha 1.3e-8, nu_m 9.9e-9 (all at the wide
// end, nubar 0.315), e_w 6.1e-8 (nubar 0.484). phi' is the worst, as at N = 64: dwidth/dphi' =
// 0.1373 at 0.315, the derivative the width feels least (d ln width / d ln phi' = 0.0024), and
// its differences carry the re-solved widths' round-off (|a2| 3.5e-12 there, about 1e-10 in
// width) over 2h = 1.2e-3. Measured at that row (check_long_wave, steps 2.4e-3 ... 1.5e-4 in
// phi'): 1.9e-7, 1.5e-7, 1.4e-6 (h = 6e-4, this test's), 2.3e-6, 2.3e-6, from h = 6e-4 down
// 2.3e-10, 1.9e-10, 0.9e-10 in width over 2h (round-off, not the step's remainder), while e_p
// goes 8.3e-7, 5.2e-8, 3.2e-9 (the O(h^4) remainder, 16x per halving), 1.7e-10.
// At 0.33 -> 0.6 the worst is 1.1e-7 (phi', width 23.3). Why 0.315: at N = 32 the A -> long-wave
// switch is at 0.3039, and between nubar 0.3102 and 0.3106 at least the two null branches' w1
// coalesce into a complex pair (Re w1 = +-0.009, c1 3.597 on both): a trace from 0.295 stops
// at 0.310581 ("long-wave neutral point (a2 = 0): line search failed"), after rows there whose
// a2 is -0.01 to -0.1 on both branches; from 0.3115 the trace's first row is at 0.3134, where
// the branches are apart again (c1 2.89, 3.17). 6.8 s (0.33 -> 0.45 alone at the default row
// tolerance 1e-4 is 40 rows, 9.4 s).
TEST(BoundaryGradient, EveryLongWaveRowOfATraceMatchesDifferences) {
  auto o = nc::testing::nubar_trace(0.315, 0.6, 8, 45, 0.04, 0.02, 20);
  o.row_tolerance = 1e-3;
  const NeutralCurve curve = check_trace_rows(o, granular_params(0.315, 34, 0.5));
  EXPECT_TRUE(curve.switches.empty());
  size_t long_wave = 0;
  for (const auto& row : curve.points) long_wave += row.long_wave;
  EXPECT_EQ(long_wave, curve.points.size());
  EXPECT_GE(long_wave, 30u);
}
