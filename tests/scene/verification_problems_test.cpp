// Issue 12: the verification problems run every scene kind whose meaning holds for them, each
// against a number known in closed form or published. What yaml/ and scenes_test.cpp already
// run (plane Poiseuille: critical_point, convergence, wavenumber_curve, contour_map,
// eigenfunction; Rayleigh-Benard: critical_point, convergence, wavenumber_curve) is not
// repeated here; neutral_curve and sensitivity need more parameters than plane Poiseuille has,
// sensitivity more than Rayleigh-Benard has (Scenes.KindsThatDoNotApplyExitTwoSayingWhy).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene/result_files.hpp"
#include "scene/run_in_process.hpp"

namespace fs = std::filesystem;
using namespace nc::result_files;

namespace {
// Writes `text` as TMPDIR/neutral_verification_<tag>.yaml and runs it in this process.
fs::path run_text(const std::string& tag, const std::string& text) {
  const fs::path yaml = fs::temp_directory_path() / ("neutral_verification_" + tag + ".yaml");
  std::ofstream(yaml) << text << "output: {plot: false}\n";
  return nc::testing::run_in_process(yaml.string(), "verification_" + tag);
}
}  // namespace

// U = 1 - 4 Y^2 (1 - y^2 on y = 2 Y): centreline 1, mean 2/3, for every Re of the sweep (to
// the 10 significant digits of sweep.csv).
TEST(VerificationProblems, PlanePoiseuilleBaseStateAndSweep) {
  const auto b = read_json(run_text("pp_base", "scene: base_state\nproblem: plane_poiseuille\ndiscretization: {N: 16}\n") /
                           "summary.json");
  EXPECT_NEAR(b["u_center"].get<double>(), 1, 1e-12);
  EXPECT_NEAR(b["ubar"].get<double>(), 2.0 / 3, 1e-12);
  const auto rows = read_csv(run_text("pp_sweep",
                                      "scene: base_sweep\nproblem: plane_poiseuille\nsweep: {parameter: Re, from: 1000, to: 3000, "
                                      "max_step: 1000}\ndiscretization: {N: 16}\n") /
                             "sweep.csv");
  ASSERT_GE(rows.size(), 2u);
  for (const auto& r : rows) EXPECT_NEAR(cell(r, "ubar"), 2.0 / 3, 1e-10) << r.at("Re");
  EXPECT_NEAR(cell(rows.back(), "Re"), 3000, 1e-9);
}

// At Orszag's critical point (Re 5772.22, alpha 1.02056) the dominant mode over alpha is the
// symmetric Tollmien-Schlichting wave, neutral to 1e-5 (Re_c = 5772.2218 at N = 64) with
// c = 0.264 at alpha = 1.0206. (dominant.json names them K and speed, not alpha and c.)
TEST(VerificationProblems, PlanePoiseuilleDispersion) {
  const auto j = read_json(run_text("pp_dispersion",
                                    "scene: dispersion\nproblem: plane_poiseuille\nstate: {Re: 5772.22}\n"
                                    "dispersion: {K_min: 0.9, K_max: 1.1, n_K: 5, modes: 2}\ndiscretization: {N: 64}\n") /
                           "dominant.json");
  EXPECT_LT(std::abs(j["growth"].get<double>()), 1e-5);
  EXPECT_NEAR(j["K"].get<double>(), 1.0206, 1e-3);
  EXPECT_NEAR(j["speed"].get<double>(), 0.264, 5e-4);
  EXPECT_EQ(j["symmetry"], "S");
}

// Conduction: T = -z, so T = 1/2 at the hot plate and -1/2 at the cold one, for every Ra.
TEST(VerificationProblems, RayleighBenardBaseStateAndSweep) {
  const auto b = read_json(run_text("rb_base", "scene: base_state\nproblem: rayleigh_benard\ndiscretization: {N: 16}\n") /
                           "summary.json");
  EXPECT_NEAR(b["T_bottom"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(b["T_top"].get<double>(), -0.5, 1e-12);
  const auto rows = read_csv(run_text("rb_sweep",
                                      "scene: base_sweep\nproblem: rayleigh_benard\nsweep: {parameter: Ra, from: 1000, to: 2000, "
                                      "max_step: 500}\ndiscretization: {N: 16}\n") /
                             "sweep.csv");
  ASSERT_GE(rows.size(), 2u);
  EXPECT_NEAR(cell(rows.back(), "Ra"), 2000, 1e-9);
}

// At (Ra, k) = (1707.762, 3.1163) the onset is neutral and stationary (Reid & Harris 1958):
// growth within 1e-5 of 0 (Ra_c = 1707.7618 at N = 32), frequency 0.
TEST(VerificationProblems, RayleighBenardDispersionAndEigenfunction) {
  const auto j = read_json(run_text("rb_dispersion",
                                    "scene: dispersion\nproblem: rayleigh_benard\nstate: {Ra: 1707.762}\n"
                                    "dispersion: {K_min: 3.0, K_max: 3.2, n_K: 5, modes: 2}\ndiscretization: {N: 32}\n") /
                           "dominant.json");
  EXPECT_LT(std::abs(j["growth"].get<double>()), 1e-5);
  EXPECT_NEAR(j["K"].get<double>(), 3.1163, 1e-3);
  EXPECT_LT(std::abs(j["frequency"].get<double>()), 1e-9);
  EXPECT_EQ(j["symmetry"], "S");
  // The temperature of that mode, by name: even about the mid-plane, largest there.
  const fs::path e = run_text("rb_eigenfunction",
                              "scene: eigenfunction\nproblem: rayleigh_benard\npanels:\n  - {k: 3.1163, Ra: 1707.762}\n"
                              "eigenfunction: {field: T, n_X: 5, n_Y: 11}\ndiscretization: {N: 32}\n");
  EXPECT_EQ(first_line(e / "eigenfunction.csv"), "X,Y,T");
  EXPECT_LT(std::abs(read_json(e / "modes.json")["panels"][0]["growth"].get<double>()), 1e-5);
  for (const auto& r : read_csv(e / "eigenfunction.csv"))
    if (cell(r, "X") == 0 && std::abs(cell(r, "Y")) < 1e-12) EXPECT_NEAR(cell(r, "T"), 1, 1e-3);
}

// A (k, Ra) map around the critical point: stable at Ra = 1650, unstable at 1770 near k_c,
// whatever the k of the grid (Ra_c(k) < 1770 for k in [2.8, 3.4]).
TEST(VerificationProblems, RayleighBenardContourMap) {
  const auto rows = read_csv(run_text("rb_map",
                                      "scene: contour_map\nproblem: rayleigh_benard\nmap: {x: k, x_min: 2.8, x_max: 3.4, n_x: 3, "
                                      "y: Ra, y_min: 1650, y_max: 1770, n_y: 2, threads: 1}\ndiscretization: {N: 24}\n") /
                             "contour_map.csv");
  ASSERT_EQ(rows.size(), 6u);
  for (const auto& r : rows) EXPECT_EQ(cell(r, "growth") > 0, cell(r, "Ra") > 1700) << r.at("k") << " " << r.at("Ra");
}

// The boundary in (Pr, Ra): the stationary onset does not depend on Pr, so Ra = 1707.762 at
// k = 3.1163 along the whole trace (Chandrasekhar 1961, ch. II): 1707.761777 at N = 24 (the
// column is K in neutral_curve.csv, whatever the problem calls it).
TEST(VerificationProblems, RayleighBenardNeutralCurveInPr) {
  const auto rows = read_csv(run_text("rb_neutral",
                                      "scene: neutral_curve\nproblem: rayleigh_benard\nneutral: {along: Pr, solve_for: Ra, from: 1, "
                                      "to: 2, mu_min: 1000, mu_max: 3000, K_min: 1, K_max: 8, n_K: 12}\ndiscretization: {N: 24}\n") /
                             "neutral_curve.csv");
  ASSERT_GE(rows.size(), 2u);
  EXPECT_NEAR(cell(rows.front(), "Pr"), 1, 1e-12);
  EXPECT_NEAR(cell(rows.back(), "Pr"), 2, 1e-12);
  for (const auto& r : rows) {
    EXPECT_NEAR(cell(r, "Ra"), 1707.762, 0.01) << r.at("Pr");
    EXPECT_NEAR(cell(r, "K"), 3.1163, 1e-3) << r.at("Pr");
    EXPECT_LT(std::abs(cell(r, "frequency")), 1e-6);
  }
}
