// A problem without the Y -> -Y symmetry, declared and registered here, in tests/, with no
// engine or scene file changed for it: it runs with one symmetry class (the whole grid), its
// residual sees Y, and every scene kind runs on it from the YAML files of
// tests/scene/one_class_problem/, each result checked against the closed form.
//
// The Swift-Hohenberg channel of own_problem_test.cpp with a drift V across the channel and a
// forcing F(Y) that sets the base state:
//   u_tau = r u - (4 + d_XX)^2 u + D u_YY - V u_Y - U u_X + F(Y),   u = 0 at Y = -+1/2,
// second order as two fields (w = u_XX + 4 u, w = 0 at the walls). The drift breaks the
// symmetry: with u = exp(V Y / 2D) psi, D u_YY - V u_Y = exp(V Y / 2D) (D psi_YY - V^2/4D psi),
// so the modes are u = exp(V Y / 2D) sin(n pi (Y + 1/2)) exp(i K X), n = 1, 2, 3, ..., neither
// even nor odd, with
//   Omega = r - (4 - K^2)^2 - D (n pi)^2 - V^2 / 4D - i U K.
// A split into S and A would force each mode to a parity it does not have. The least stable
// mode is n = 1 at K = 2; the neutral curve in K is r = (4 - K^2)^2 + D pi^2 + V^2/4D; the
// boundary in (D, r) is r = pi^2 D + V^2 / 4D (dr/dD = pi^2 - V^2/4D^2, dr/dV = V/2D).
// F(Y) = -(r - 16) g - D g'' + V g' with g = 1/4 - Y^2 makes the base state u = g exactly (w =
// 4 u): a residual that did not see Y could not have it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "neutral/core/registry.hpp"
#include "neutral/scene/config.hpp"
#include "neutral/scene/scene.hpp"
#include "scene/result_files.hpp"
#include "scene/run_in_process.hpp"
#include "scene/swift_hohenberg_base.hpp"

namespace fs = std::filesystem;
using namespace nc;
using namespace nc::result_files;

namespace {

class DriftChannel : public nc::testing::SwiftHohenbergBase<DriftChannel> {
 public:
  enum Param { kR = 0, kD, kV, kU };
  std::string name() const override { return "drift_channel"; }
  std::string citation() const override { return "tests/scene/one_class_problem_test.cpp (a known spectrum)"; }
  // One class: the fields' parities (SwiftHohenbergBase's) are not read.
  bool mirror_symmetric() const override { return false; }
  std::vector<ParamInfo> parameters() const override {
    return {{"r", ParamRole::State, 12.0, {0.0, 1e6, false, true}, "growth of the linear term"},
            {"D", ParamRole::Material, 1.0, {0.0, 100.0, false, true}, "diffusivity across the channel"},
            {"V", ParamRole::Material, 2.0, {-100.0, 100.0, true, true}, "drift across the channel"},
            {"U", ParamRole::Material, 0.5, {-100.0, 100.0, true, true}, "advection speed along the channel"}};
  }
  std::vector<std::pair<std::string, double>> base_summary(const double*, const std::vector<std::vector<double>>& q,
                                                           const std::vector<double>& w) const override {
    double mean = 0;
    for (size_t i = 0; i < w.size(); ++i) mean += w[i] * q[0][i];
    return {{"u_mean", mean}};
  }
  template <class S>
  void interior_t(const S* p, double Y, const Jet<S>* q, const S* q_t, S* r) const {
    const Jet<S>&u = q[0], &w = q[1];
    const S forcing = -(p[kR] - 16.0) * (0.25 - Y * Y) + 2.0 * p[kD] - 2.0 * Y * p[kV];
    r[0] = (p[kR] * u - (dX(dX(w)) + 4.0 * w) + p[kD] * dY(dY(u)) - p[kV] * dY(u) - p[kU] * dX(u)).v + forcing - q_t[0];
    r[1] = w_row(q);
  }
};

const bool registered = register_problem("drift_channel", [] { return std::make_unique<DriftChannel>(); },
                                         nc::testing::swift_hohenberg_presentation({"V", "u_mean"}));

double growth(double r, double D, double V, double K, int n = 1) {
  return r - std::pow(4 - K * K, 2) - D * std::pow(n * M_PI, 2) - V * V / (4 * D);
}
double critical_r(double D, double V) { return M_PI * M_PI * D + V * V / (4 * D); }

std::string yaml_path(const std::string& stem) {
  return std::string(NEUTRAL_SOURCE_DIR) + "/tests/scene/one_class_problem/" + stem + ".yaml";
}

// Runs tests/scene/one_class_problem/STEM.yaml in this process, as the tool would.
fs::path run_scene(const std::string& stem) { return nc::testing::run_in_process(yaml_path(stem), "one_class_" + stem); }

// The scene's file with `sets`, refused: the message.
std::string refusal(const std::string& stem, const std::vector<std::string>& sets) {
  try {
    read_scene(yaml_path(stem), sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// One class, S: the keys that choose a class offer no A, and a scene asking for it is refused.
TEST(OneClassProblem, HasOneClass) {
  ASSERT_TRUE(registered);
  const std::string keys = describe_schema("drift_channel");
  EXPECT_NE(keys.find("material.V = 2"), std::string::npos) << keys;
  EXPECT_NE(keys.find("no Y -> -Y symmetry: one class), one of S, either"), std::string::npos) << keys;
  EXPECT_NE(refusal("critical_point", {"critical.symmetry=A"}).find("'critical.symmetry' = A is not a class of problem drift_channel"),
            std::string::npos);
  EXPECT_NE(refusal("eigenfunction_class_a", {}).find("has no Y -> -Y symmetry"), std::string::npos);
}

// u = 1/4 - Y^2 whatever the parameters (the forcing is built for it): mean 1/6, and every node
// of the profile on the parabola (to the 10 significant digits of the CSV files).
TEST(OneClassProblem, BaseStateSeesY) {
  const fs::path b = run_scene("base_state");
  EXPECT_NEAR(read_json(b / "summary.json")["u_mean"].get<double>(), 1.0 / 6, 1e-12);
  const auto rows = read_csv(b / "profile.csv");
  ASSERT_GE(rows.size(), 10u);
  for (const auto& r : rows) EXPECT_NEAR(cell(r, "u"), 0.25 - std::pow(cell(r, "Y"), 2), 1e-10) << r.at("Y");
  const auto sweep = read_csv(run_scene("base_sweep") / "sweep.csv");
  ASSERT_GE(sweep.size(), 2u);
  for (const auto& r : sweep) EXPECT_NEAR(cell(r, "u_mean"), 1.0 / 6, 1e-10) << r.at("V");
  EXPECT_NEAR(cell(sweep.back(), "V"), 3, 1e-9);
}

// r = 12, D = 1, V = 2, U = 0.5: rank k is n = k + 1, every mode in the one class S.
TEST(OneClassProblem, DispersionIsTheWholeSpectrum) {
  const fs::path d = run_scene("dispersion");
  const auto j = read_json(d / "dominant.json");
  EXPECT_NEAR(j["K"].get<double>(), 2, 1e-5);
  EXPECT_NEAR(j["growth"].get<double>(), growth(12, 1, 2, 2), 1e-8);
  EXPECT_NEAR(j["speed"].get<double>(), 0.5, 1e-8);
  const auto rows = read_csv(d / "dispersion.csv");
  ASSERT_EQ(rows.size(), 9u * 3u);
  for (const auto& r : rows) {
    EXPECT_EQ(r.at("symmetry"), "S");
    const int n = static_cast<int>(cell(r, "rank")) + 1;
    const double exact = growth(12, 1, 2, cell(r, "K"), n);
    EXPECT_NEAR(cell(r, "growth"), exact, 1e-6 * std::abs(exact)) << "rank " << r.at("rank") << " K " << r.at("K");
    EXPECT_NEAR(cell(r, "speed"), 0.5, 1e-8);
  }
}

// The n = 1 mode exp(V Y / 2D) sin(pi (Y + 1/2)) at X = 0 (real there, largest node 1): the
// ratio to the closed form is one number across the channel.
TEST(OneClassProblem, EigenfunctionLeansWithTheDrift) {
  const fs::path e = run_scene("eigenfunction");
  const auto j = read_json(e / "modes.json");
  EXPECT_NEAR(j["panels"][0]["growth"].get<double>(), growth(12, 1, 2, 2), 1e-8);
  EXPECT_EQ(j["panels"][0]["symmetry"], "S");
  double ratio = NAN;
  int rows = 0;
  for (const auto& r : read_csv(e / "eigenfunction.csv")) {
    const double Y = cell(r, "Y");
    if (cell(r, "X") != 0 || std::abs(Y) > 0.45) continue;
    const double exact = std::exp(Y) * std::sin(M_PI * (Y + 0.5));  // V / 2D = 1
    if (std::isnan(ratio)) ratio = cell(r, "u") / exact;
    EXPECT_NEAR(cell(r, "u") / exact, ratio, 1e-6 * ratio) << "Y " << Y;
    ++rows;
  }
  EXPECT_GE(rows, 5);
  EXPECT_GT(ratio, 0);
}

// r_c = pi^2 D + V^2 / 4D at K = 2, speed U; against N too.
TEST(OneClassProblem, CriticalPointAndConvergence) {
  const auto j = read_json(run_scene("critical_point") / "critical.json");
  EXPECT_NEAR(j["r"].get<double>(), critical_r(0.8, 2), 1e-9);
  EXPECT_NEAR(j["K"].get<double>(), 2, 1e-7);
  EXPECT_NEAR(j["speed"].get<double>(), 0.5, 1e-9);
  const auto rows = read_csv(run_scene("convergence") / "convergence.csv");
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& r : rows) EXPECT_NEAR(cell(r, "mu"), critical_r(1, 2), 1e-6 * critical_r(1, 2)) << r.at("method") << " " << r.at("N");
}

// Every point of the traced r(K) on (4 - K^2)^2 + pi^2 + 1 (D = 1, V = 2).
TEST(OneClassProblem, WavenumberCurve) {
  const fs::path w = run_scene("wavenumber_curve");
  const auto rows = read_csv(w / "neutral_curve.csv");
  ASSERT_GE(rows.size(), 5u);
  for (const auto& r : rows) {
    const double K = cell(r, "K");
    EXPECT_NEAR(cell(r, "r"), std::pow(4 - K * K, 2) + critical_r(1, 2), 1e-7 * cell(r, "r")) << "K " << K;
  }
  EXPECT_NEAR(read_json(w / "critical.json")["r"].get<double>(), critical_r(1, 2), 1e-8);
}

// The traced boundary r = pi^2 D + V^2 / 4D, at K = 2, with its gradient in V and its slope.
TEST(OneClassProblem, NeutralCurve) {
  const auto rows = read_csv(run_scene("neutral_curve") / "neutral_curve.csv");
  ASSERT_GE(rows.size(), 2u);
  EXPECT_NEAR(cell(rows.front(), "D"), 0.6, 1e-12);
  EXPECT_NEAR(cell(rows.back(), "D"), 1.0, 1e-12);
  for (const auto& r : rows) {
    const double D = cell(r, "D");
    EXPECT_NEAR(cell(r, "r"), critical_r(D, 2), 1e-8) << D;
    EXPECT_NEAR(cell(r, "K"), 2, 1e-6);
    EXPECT_NEAR(cell(r, "dr_dD"), M_PI * M_PI - 1 / (D * D), 1e-5) << D;
    EXPECT_NEAR(cell(r, "dr_dV"), 1 / D, 1e-6) << D;
    EXPECT_NEAR(cell(r, "dr_dU"), 0, 1e-6);
    EXPECT_EQ(r.at("symmetry") + r.at("onset"), "Sfinite-K");
  }
}

// A (K, r) map: the growth of the least stable mode at each point.
TEST(OneClassProblem, ContourMap) {
  const auto rows = read_csv(run_scene("contour_map") / "contour_map.csv");
  ASSERT_EQ(rows.size(), 9u);
  for (const auto& r : rows) EXPECT_NEAR(cell(r, "growth"), growth(cell(r, "r"), 1, 2, cell(r, "K")), 1e-8);
}

// Families in V: each boundary r = pi^2 D + V^2 / 4D.
TEST(OneClassProblem, Sensitivity) {
  const auto rows = read_csv(run_scene("sensitivity") / "families.csv");
  ASSERT_GE(rows.size(), 4u);
  for (const auto& r : rows) {
    EXPECT_EQ(r.at("parameter"), "V");
    EXPECT_NEAR(cell(r, "r"), critical_r(cell(r, "D"), cell(r, "value")), 1e-8);
  }
}
