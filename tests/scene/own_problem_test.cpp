// docs/adding-a-problem.md proved: a problem declared and registered here, in tests/, with no
// engine or scene file changed for it, runs every scene kind from the YAML files of
// tests/scene/own_problem/, and each result is the problem's known spectrum.
//
// A Swift-Hohenberg operator along a channel with diffusion across it and advection along it:
//   u_tau = r u - (4 + d_XX)^2 u + D u_YY - U u_X,   u = 0 at Y = -+1/2,
// written second order as two fields, w = u_XX + 4 u (an algebraic row, as continuity is in
// plane Poiseuille flow) and u_tau = r u - (w_XX + 4 w) + D u_YY - U u_X; w = 0 at the walls.
// Modes u = cos(n pi Y) exp(i K X) (n odd: symmetric) and sin(n pi Y) exp(i K X) (n even:
// antisymmetric), w = (4 - K^2) u:
//   Omega = r - (4 - K^2)^2 - D (n pi)^2 - i U K.
// So the least stable mode is n = 1 at K = 2, with growth r - D pi^2 and speed U; the neutral
// curve in K is r = (4 - K^2)^2 + D pi^2, its critical point r_c = D pi^2 at K_c = 2; the
// boundary in (D, r) is the line r = pi^2 D, whatever U. At K -> 0, Omega -> r - 16 - D pi^2:
// no mass mode, so the tracer has no long-wave competitor.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "neutral/core/registry.hpp"
#include "neutral/scene/scene.hpp"
#include "scene/result_files.hpp"
#include "scene/run_in_process.hpp"
#include "scene/swift_hohenberg_base.hpp"

namespace fs = std::filesystem;
using namespace nc;
using namespace nc::result_files;

namespace {

class SwiftHohenbergChannel : public nc::testing::SwiftHohenbergBase<SwiftHohenbergChannel> {
 public:
  enum Param { kR = 0, kD, kU };
  std::string name() const override { return "swift_hohenberg_channel"; }
  std::string citation() const override { return "tests/scene/own_problem_test.cpp (a known spectrum)"; }
  std::vector<ParamInfo> parameters() const override {
    return {{"r", ParamRole::State, 5.0, {0.0, 1e6, false, true}, "growth of the linear term"},
            {"D", ParamRole::Material, 1.0, {0.0, 100.0, false, true}, "diffusivity across the channel"},
            {"U", ParamRole::Material, 1.0, {-100.0, 100.0, true, true}, "advection speed along the channel"}};
  }
  std::vector<std::pair<std::string, double>> base_summary(const double*, const std::vector<std::vector<double>>& q,
                                                           const std::vector<double>& w) const override {
    return {{"u_center", q[0][w.size() / 2]}};
  }
  template <class S>
  void interior_t(const S* p, const Jet<S>* q, const S* q_t, S* r) const {
    const Jet<S>&u = q[0], &w = q[1];
    r[0] = (p[kR] * u - (dX(dX(w)) + 4.0 * w) + p[kD] * dY(dY(u)) - p[kU] * dX(u)).v - q_t[0];
    r[1] = w_row(q);
  }
};

const bool registered = register_problem("swift_hohenberg_channel", [] { return std::make_unique<SwiftHohenbergChannel>(); },
                                         nc::testing::swift_hohenberg_presentation({"r", "u_center"}));

double growth(double r, double D, double K, int n = 1) { return r - std::pow(4 - K * K, 2) - D * std::pow(n * M_PI, 2); }

// Runs tests/scene/own_problem/STEM.yaml in this process, as the tool would; returns its directory.
fs::path run_own(const std::string& stem, const std::vector<std::string>& sets = {}) {
  return nc::testing::run_in_process(std::string(NEUTRAL_SOURCE_DIR) + "/tests/scene/own_problem/" + stem + ".yaml",
                                     "own_problem_" + stem, sets);
}

}  // namespace

TEST(OwnProblem, IsRegisteredBesideTheToolsOwn) {
  ASSERT_TRUE(registered);
  EXPECT_NE(make_problem("swift_hohenberg_channel"), nullptr);
  const std::string keys = describe_schema("swift_hohenberg_channel");
  EXPECT_NE(keys.find("material.D = 1"), std::string::npos) << keys;
  EXPECT_NE(keys.find("neutral.along = D"), std::string::npos) << keys;
  EXPECT_NE(keys.find("sensitivity.U = []"), std::string::npos) << keys;
  EXPECT_EQ(keys.find("does not apply"), std::string::npos) << keys;
}

// u = 0: the base state of a linear homogeneous problem, to Newton's round-off.
TEST(OwnProblem, BaseStateAndSweep) {
  const fs::path b = run_own("base_state");
  // Each profile field with its per-node error estimate (issue 10).
  EXPECT_EQ(first_line(b / "profile.csv"), "Y,u,u_error");
  EXPECT_LT(std::abs(read_json(b / "summary.json")["u_center"].get<double>()), 1e-12);
  const fs::path s = run_own("base_sweep");
  const auto rows = read_csv(s / "sweep.csv");
  ASSERT_GE(rows.size(), 2u);
  for (const auto& r : rows) EXPECT_LT(std::abs(cell(r, "u_center")), 1e-12);
  EXPECT_NEAR(cell(rows.back(), "r"), 5, 1e-9);
}

// r = 12, D = 1, U = 0.5: the dominant mode at K = 2, growth 12 - pi^2, speed 0.5.
TEST(OwnProblem, Dispersion) {
  const fs::path d = run_own("dispersion");
  const auto j = read_json(d / "dominant.json");
  EXPECT_NEAR(j["K"].get<double>(), 2, 1e-5);
  EXPECT_NEAR(j["growth"].get<double>(), growth(12, 1, 2), 1e-8);
  EXPECT_NEAR(j["speed"].get<double>(), 0.5, 1e-8);
  EXPECT_EQ(j["symmetry"], "S");
  for (const auto& r : read_csv(d / "dispersion.csv")) {
    // rank 0, 1, 2: n = 1, 3, 5 in S and 2, 4, 6 in A.
    const int n = 2 * static_cast<int>(cell(r, "rank")) + (r.at("symmetry") == "S" ? 1 : 2);
    EXPECT_NEAR(cell(r, "growth"), growth(12, 1, cell(r, "K"), n), 1e-6 * std::abs(growth(12, 1, cell(r, "K"), n)))
        << r.at("symmetry") << " rank " << r.at("rank") << " K " << r.at("K");
  }
}

// Panel 0: cos(pi Y), max 1 at Y = 0 (X = 0, real there); panel 1 (A): sin(2 pi Y), zero on
// the centreline.
TEST(OwnProblem, Eigenfunction) {
  const fs::path e = run_own("eigenfunction");
  EXPECT_EQ(first_line(e / "eigenfunction.csv"), "panel,X,Y,u");
  const auto j = read_json(e / "modes.json");
  EXPECT_NEAR(j["panels"][0]["growth"].get<double>(), growth(12, 1, 2), 1e-8);
  EXPECT_NEAR(j["panels"][1]["growth"].get<double>(), growth(10, 1, 1.5, 2), 1e-8);
  EXPECT_EQ(j["panels"][1]["symmetry"], "A");
  for (const auto& r : read_csv(e / "eigenfunction.csv")) {
    if (cell(r, "X") != 0) continue;
    const double Y = cell(r, "Y");
    if (cell(r, "panel") == 0) EXPECT_NEAR(cell(r, "u"), std::cos(M_PI * Y), 1e-6) << "Y " << Y;
    if (cell(r, "panel") == 1) EXPECT_NEAR(std::abs(cell(r, "u")), std::abs(std::sin(2 * M_PI * Y)), 1e-6) << "Y " << Y;
  }
}

// r_c = D pi^2 = 0.8 pi^2 at K_c = 2, speed U = 0.5; against N too.
TEST(OwnProblem, CriticalPointAndConvergence) {
  const auto j = read_json(run_own("critical_point") / "critical.json");
  EXPECT_NEAR(j["r"].get<double>(), 0.8 * M_PI * M_PI, 1e-9);
  EXPECT_NEAR(j["K"].get<double>(), 2, 1e-7);
  EXPECT_NEAR(j["speed"].get<double>(), 0.5, 1e-9);
  const auto rows = read_csv(run_own("convergence") / "convergence.csv");
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& r : rows) EXPECT_NEAR(cell(r, "mu"), M_PI * M_PI, 1e-6 * M_PI * M_PI) << r.at("method") << " " << r.at("N");
}

// Every point of the traced r(K) on (4 - K^2)^2 + pi^2; the minimum at the critical point.
TEST(OwnProblem, WavenumberCurve) {
  const fs::path w = run_own("wavenumber_curve");
  // Each row with its error estimate and what it is the error of (issue 10).
  EXPECT_EQ(first_line(w / "neutral_curve.csv"), "K,r,omega,speed,branch,growth,error,error_of");
  const auto rows = read_csv(w / "neutral_curve.csv");
  ASSERT_GE(rows.size(), 5u);
  for (const auto& r : rows) {
    const double K = cell(r, "K");
    EXPECT_NEAR(cell(r, "r"), std::pow(4 - K * K, 2) + M_PI * M_PI, 1e-7 * cell(r, "r")) << "K " << K;
  }
  EXPECT_NEAR(read_json(w / "critical.json")["r"].get<double>(), M_PI * M_PI, 1e-8);
}

// The traced boundary is the line r = pi^2 D at K = 2, one symmetric finite-K branch.
TEST(OwnProblem, NeutralCurve) {
  const fs::path n = run_own("neutral_curve");
  // The gradient in U, then the curve's own slope dr_dD (D is a material parameter: once).
  EXPECT_EQ(first_line(n / "neutral_curve.csv"), "D,r,K,frequency,speed,symmetry,branch,onset,error,K_error,dr_dU,dr_dD");
  const auto rows = read_csv(n / "neutral_curve.csv");
  ASSERT_GE(rows.size(), 2u);
  EXPECT_NEAR(cell(rows.front(), "D"), 0.6, 1e-12);
  EXPECT_NEAR(cell(rows.back(), "D"), 1.0, 1e-12);
  for (const auto& r : rows) {
    EXPECT_NEAR(cell(r, "r"), M_PI * M_PI * cell(r, "D"), 1e-8) << r.at("D");
    EXPECT_NEAR(cell(r, "K"), 2, 1e-6);
    EXPECT_NEAR(cell(r, "dr_dD"), M_PI * M_PI, 1e-5);
    EXPECT_NEAR(cell(r, "dr_dU"), 0, 1e-6);
    EXPECT_EQ(r.at("symmetry") + r.at("onset"), "Sfinite-K");
  }
}

// A (K, r) map: the least stable mode's growth at each K; a (D, r) map: the dominant growth
// over K, at K = 2.
TEST(OwnProblem, ContourMaps) {
  const fs::path k = run_own("contour_map");
  EXPECT_EQ(first_line(k / "contour_map.csv"), "K,r,growth,symmetry,error,growth_error");
  const auto rows = read_csv(k / "contour_map.csv");
  ASSERT_EQ(rows.size(), 9u);
  for (const auto& r : rows) EXPECT_NEAR(cell(r, "growth"), growth(cell(r, "r"), 1, cell(r, "K")), 1e-8);
  const fs::path p = run_own("contour_map_parameters");
  EXPECT_EQ(first_line(p / "contour_map.csv"), "D,r,growth,K,symmetry,error,growth_error");
  const auto prow = read_csv(p / "contour_map.csv");
  ASSERT_EQ(prow.size(), 4u);
  for (const auto& r : prow) {
    EXPECT_NEAR(cell(r, "growth"), growth(cell(r, "r"), cell(r, "D"), 2), 1e-7);
    EXPECT_NEAR(cell(r, "K"), 2, 1e-4);
  }
}

// Families in U: the same boundary r = pi^2 D for each U, moving at speed U.
TEST(OwnProblem, Sensitivity) {
  const fs::path s = run_own("sensitivity");
  const auto rows = read_csv(s / "families.csv");
  ASSERT_GE(rows.size(), 4u);
  for (const auto& r : rows) {
    EXPECT_EQ(r.at("parameter"), "U");
    EXPECT_NEAR(cell(r, "r"), M_PI * M_PI * cell(r, "D"), 1e-8);
    EXPECT_NEAR(cell(r, "speed"), cell(r, "value"), 1e-8);
  }
}
