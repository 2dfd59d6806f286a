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
#include <map>
#include <string>
#include <vector>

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
// summary.json of a base state of `problem` at its defaults, N = 16.
nlohmann::json base_summary(const std::string& tag, const std::string& problem) {
  return read_json(run_text(tag, "scene: base_state\nproblem: " + problem + "\ndiscretization: {N: 16}\n") / "summary.json");
}
// sweep.csv of a base sweep of `problem` in `parameter` from `from` to `to`, N = 16.
std::vector<std::map<std::string, std::string>> sweep_rows(const std::string& tag, const std::string& problem,
                                                           const std::string& parameter, int from, int to, int step) {
  return read_csv(run_text(tag, "scene: base_sweep\nproblem: " + problem + "\nsweep: {parameter: " + parameter +
                                    ", from: " + std::to_string(from) + ", to: " + std::to_string(to) + ", max_step: " +
                                    std::to_string(step) + "}\ndiscretization: {N: 16}\n") /
                  "sweep.csv");
}
// The output of a dispersion scene of `problem` at `state`, K in [K_min, K_max], N.
fs::path dispersion(const std::string& tag, const std::string& problem, const std::string& state, double K_min,
                    double K_max, int N) {
  return run_text(tag, "scene: dispersion\nproblem: " + problem + "\nstate: {" + state + "}\ndispersion: {K_min: " +
                           std::to_string(K_min) + ", K_max: " + std::to_string(K_max) +
                           ", n_K: 5, modes: 2}\ndiscretization: {N: " + std::to_string(N) + "}\n");
}
}  // namespace

// U = 1 - 4 Y^2 (1 - y^2 on y = 2 Y): centreline 1, mean 2/3, for every Re of the sweep (to
// the 10 significant digits of sweep.csv).
TEST(VerificationProblems, PlanePoiseuilleBaseStateAndSweep) {
  const auto b = base_summary("pp_base", "plane_poiseuille");
  EXPECT_NEAR(b["u_center"].get<double>(), 1, 1e-12);
  EXPECT_NEAR(b["ubar"].get<double>(), 2.0 / 3, 1e-12);
  const auto rows = sweep_rows("pp_sweep", "plane_poiseuille", "Re", 1000, 3000, 1000);
  ASSERT_GE(rows.size(), 2u);
  for (const auto& r : rows) EXPECT_NEAR(cell(r, "ubar"), 2.0 / 3, 1e-10) << r.at("Re");
  EXPECT_NEAR(cell(rows.back(), "Re"), 3000, 1e-9);
}

// At Orszag's critical point (Re 5772.22, alpha 1.02056) the dominant mode over alpha is the
// symmetric Tollmien-Schlichting wave, neutral to 1e-5 (Re_c = 5772.2218 at N = 64) with
// c = 0.264 at alpha = 1.0206, under those names (the problem's presentation; granular flow's
// are K and speed).
TEST(VerificationProblems, PlanePoiseuilleDispersion) {
  const fs::path out = dispersion("pp_dispersion", "plane_poiseuille", "Re: 5772.22", 0.9, 1.1, 64);
  const auto j = read_json(out / "dominant.json");
  EXPECT_LT(std::abs(j["growth"].get<double>()), 1e-5);
  EXPECT_NEAR(j["alpha"].get<double>(), 1.0206, 1e-3);
  EXPECT_NEAR(j["c"].get<double>(), 0.264, 5e-4);
  EXPECT_TRUE(j.contains("alpha_error") && j.contains("c_error") && !j.contains("K") && !j.contains("speed")) << j.dump();
  EXPECT_EQ(first_line(out / "dispersion.csv"), "alpha,symmetry,rank,growth,frequency,c,error,confirmed");
  EXPECT_EQ(j["symmetry"], "S");
}

// Conduction: T = -z, so T = 1/2 at the hot plate and -1/2 at the cold one, for every Ra.
TEST(VerificationProblems, RayleighBenardBaseStateAndSweep) {
  const auto b = base_summary("rb_base", "rayleigh_benard");
  EXPECT_NEAR(b["T_bottom"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(b["T_top"].get<double>(), -0.5, 1e-12);
  const auto rows = sweep_rows("rb_sweep", "rayleigh_benard", "Ra", 1000, 2000, 500);
  ASSERT_GE(rows.size(), 2u);
  EXPECT_NEAR(cell(rows.back(), "Ra"), 2000, 1e-9);
}

// At (Ra, k) = (1707.762, 3.1163) the onset is neutral and stationary (Reid & Harris 1958):
// growth within 1e-5 of 0 (Ra_c = 1707.7618 at N = 32), frequency 0.
TEST(VerificationProblems, RayleighBenardDispersionAndEigenfunction) {
  const auto j = read_json(dispersion("rb_dispersion", "rayleigh_benard", "Ra: 1707.762", 3.0, 3.2, 32) / "dominant.json");
  EXPECT_LT(std::abs(j["growth"].get<double>()), 1e-5);
  EXPECT_NEAR(j["k"].get<double>(), 3.1163, 1e-3);
  EXPECT_LT(std::abs(j["frequency"].get<double>()), 1e-9);
  EXPECT_EQ(j["symmetry"], "S");
  // A zero frequency and speed (named c here) have no relative error of their own: they are
  // relative to |Omega| (and |Omega| / k), and absolutely at the eigenvalue's round-off floor,
  // 1e-14 N^2 = 1.024e-11 at N = 32 (before: 1e283 and 3.6e276, relative to 1e-300). At this
  // near-neutral point |Omega| = 1.7e-6, so the relative values are up to 1.024e-11 / 1.7e-6 =
  // 6e-6 (measured: absolute 7.3e-12, the mode's N against 1.5 N error times |Omega|, which bounds
  // the frequency's as well; relative 4.3e-6). Before the field z was dropped from the problem
  // (its pencil changed) it was below 1e-12: a round-off number, not a property to pin.
  const double omega = std::hypot(j["growth"].get<double>(), j["frequency"].get<double>());
  EXPECT_LT(j["frequency_error_absolute"].get<double>(), 1.024e-11);
  for (const char* key : {"frequency_error", "c_error"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_LT(j[key].get<double>(), 1.024e-11 / omega) << key;
  }
  // The largest is the growth's, relative to a growth of 1.7e-6 (near neutral): 8e-6.
  EXPECT_LT(j["error"].get<double>(), 1e-3);
  EXPECT_GE(j["frequency_error"].get<double>(), 1.024e-11);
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
  const std::string map = "map: {x: k, x_min: 2.8, x_max: 3.4, n_x: 3, y: Ra, y_min: 1650, y_max: 1770, n_y: 2, threads: 1}";
  const auto rows = read_csv(run_text("rb_map", "scene: contour_map\nproblem: rayleigh_benard\n" + map + "\ndiscretization: {N: 24}\n") /
                             "contour_map.csv");
  ASSERT_EQ(rows.size(), 6u);
  for (const auto& r : rows) EXPECT_EQ(cell(r, "growth") > 0, cell(r, "Ra") > 1700) << r.at("k") << " " << r.at("Ra");
}

// The boundary in (Pr, Ra): the stationary onset does not depend on Pr, so Ra = 1707.762 at
// k = 3.1163 along the whole trace (Chandrasekhar 1961, ch. II): 1707.761777 at N = 24 (the
// columns named as the problem names them: k and c).
TEST(VerificationProblems, RayleighBenardNeutralCurveInPr) {
  const std::string neutral =
      "neutral: {along: Pr, solve_for: Ra, from: 1, to: 2, mu_min: 1000, mu_max: 3000, K_min: 1, K_max: 8, n_K: 12}";
  const fs::path out = run_text("rb_neutral", "scene: neutral_curve\nproblem: rayleigh_benard\n" + neutral + "\ndiscretization: {N: 24}\n");
  EXPECT_EQ(first_line(out / "neutral_curve.csv").rfind("Pr,Ra,k,frequency,c,symmetry,branch,onset,error,k_error,", 0), 0u)
      << first_line(out / "neutral_curve.csv");
  const auto rows = read_csv(out / "neutral_curve.csv");
  ASSERT_GE(rows.size(), 2u);
  EXPECT_NEAR(cell(rows.front(), "Pr"), 1, 1e-12);
  EXPECT_NEAR(cell(rows.back(), "Pr"), 2, 1e-12);
  for (const auto& r : rows) {
    EXPECT_NEAR(cell(r, "Ra"), 1707.762, 0.01) << r.at("Pr");
    EXPECT_NEAR(cell(r, "k"), 3.1163, 1e-3) << r.at("Pr");
    EXPECT_LT(std::abs(cell(r, "frequency")), 1e-6);
  }
}
