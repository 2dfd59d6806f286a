// Every scene in yaml/ runs (at reduced N), exits 0 and writes the files its kind promises,
// with the promised CSV headers; numbers in them agree with a direct library solve.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "base_fixture.hpp"
#include "scene/result_files.hpp"
#include "neutral/neutral/boundary_gradient.hpp"
#include "neutral/neutral/neutral_system.hpp"
#include "neutral/scene/scene.hpp"
#include "neutral/stability/stability_point.hpp"
#include "neutral/neutral/neutral_errors.hpp"
#include "neutral/neutral/neutral_system.hpp"
#include "scene/run_tool.hpp"

namespace fs = std::filesystem;
using namespace nc;
using namespace nc::result_files;

namespace {

// Runs a scene through the executable; returns the output directory.
// Reduced size: base scenes at N = 32; stability scenes keep their N (point C needs 64 for its
// antisymmetric mode to pass the 1.5 N check) and scan fewer wavenumbers.
// Each test has its own directory: tests run in parallel (ctest -j2), and two of them running
// one scene into one directory would remove each other's files.
fs::path run_scene(const std::string& stem, const std::string& extra = "") {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const fs::path out = fs::temp_directory_path() / ("neutral_scene_" + stem + "_" + test + (extra.empty() ? "" : "_set"));
  fs::remove_all(out);
  const std::string yaml = std::string(NEUTRAL_SOURCE_DIR) + "/yaml/" + stem + ".yaml";
  const std::string kind = read_scene(yaml, {}).kind;
  const std::string reduce = kind == "dispersion"      ? "--set dispersion.n_K=12 "
                             : kind == "neutral_curve" ? "--set neutral.to=0.09 --set discretization.N=32 --set neutral.n_K=20 "
                             : kind == "critical_point" ? ""  // 20 ms at full size; N = 32 gives Re_c 5774.8
                             : kind == "convergence"
                                 ? "--set 'convergence.chebyshev_N=[24, 40]' --set 'convergence.fd_N=[40]' --set 'convergence.fd_orders=[4]' "
                             : kind == "contour_map"
                                 ? (stem == "contour_map" ? "--set map.n_x=2 --set map.n_y=2 --set map.n_K=8 --set map.x_max=0.4 --set map.y_min=0.04 --set discretization.N=32 "
                                                           : "--set map.x_min=0.98 --set map.x_max=1.06 --set map.n_x=5 --set map.y_min=5600 --set map.y_max=5800 --set map.n_y=2 ")
                             : kind == "sensitivity"
                                 ? "--set neutral.from=0.08 --set neutral.to=0.1 --set neutral.mu_min=15 --set neutral.mu_max=40 "
                                   "--set discretization.N=32 --set neutral.n_K=16 --set 'sensitivity.e_p=[0.95, 1.0]' "
                                   "--set 'sensitivity.e_w=[0.5]' --set sensitivity.steps=0 "
                             : kind == "eigenfunction" ? "--set eigenfunction.n_X=21 --set eigenfunction.n_Y=21 "
                             : kind == "wavenumber_curve" ? "--set curve.mu_max=2e4 --set curve.K_min=0.6 --set curve.K_max=4.5 "
                                                            "--set discretization.N=" + std::string(stem.find("orr") == 0 ? "64 " : "24 ")
                                                        : "--set discretization.N=32 ";
  const std::string cmd = std::string(NEUTRAL_BINARY) + " " + yaml + " --out " + out.string() + " " + reduce + extra + " > " +
                          (out.string() + ".log") + " 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 0) << cmd;
  return out;
}

// Relative agreement to 1e-9: a stored answer printed with 10 significant digits (%.10g).
void expect_digits(double actual, double stored, const std::string& what) {
  EXPECT_NEAR(actual, stored, 1e-9 * std::abs(stored)) << what;
}

const std::map<std::string, std::vector<std::string>> kFiles = {
    {"base_state", {"profile.csv", "summary.json", "profile.png"}},
    {"base_sweep", {"sweep.csv", "summary.json", "sweep.png"}},
    {"dispersion", {"dispersion.csv", "dominant.json", "dispersion.png"}},
    {"eigenfunction", {"eigenfunction.csv", "modes.json", "eigenfunction.png"}},
    {"neutral_curve", {"neutral_curve.csv", "switches.csv", "summary.json", "neutral_curve.png"}},
    {"contour_map", {"contour_map.csv", "summary.json", "contour_map.png"}},
    {"critical_point", {"critical.json"}},
    {"convergence", {"convergence.csv", "summary.json", "convergence.png"}},
    {"sensitivity", {"families.csv", "sensitivity.csv", "movement.csv", "reference.csv", "prediction.csv", "summary.json",
                     "families.png"}},  // steps = 0: no sensitivity.png
    {"wavenumber_curve", {"neutral_curve.csv", "critical.json", "summary.json", "neutral_curve.png"}},
};

// The column `col` of a CSV result file: every cell a finite number in [0, bound) (a relative
// error estimate: at or above 1 the run would resolve nothing), or empty where allow_empty
// (sensitivity.csv's rows without a boundary). At least one number.
void expect_error_column(const fs::path& file, const std::string& col, double bound = 1.0, bool allow_empty = false,
                         int min_rows = 1) {
  std::ifstream in(file);
  std::string line;
  ASSERT_TRUE(std::getline(in, line)) << file;
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::stringstream ss(l);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    if (!l.empty() && l.back() == ',') out.push_back("");
    return out;
  };
  const auto header = split(line);
  const auto it = std::find(header.begin(), header.end(), col);
  ASSERT_NE(it, header.end()) << file << " has no column " << col << " (header " << line << ")";
  const size_t k = it - header.begin();
  int numbers = 0;
  while (std::getline(in, line)) {
    const auto cells = split(line);
    ASSERT_GT(cells.size(), k) << file << ": " << line;
    if (cells[k].empty() && allow_empty) continue;
    const double v = std::stod(cells[k]);
    EXPECT_TRUE(std::isfinite(v) && v >= 0 && v < bound) << file << ", " << col << " = " << cells[k];
    ++numbers;
  }
  EXPECT_GE(numbers, min_rows) << file << ": no " << col;
}

// A JSON result file's field `key` (at the top and in each of `list`'s entries if given).
void expect_error_field(const fs::path& file, const std::string& key, const std::string& list = "") {
  std::ifstream in(file);
  const auto j = nlohmann::json::parse(in);
  ASSERT_TRUE(j.contains(key) && j[key].is_number()) << file << " has no number " << key;
  const double v = j[key].get<double>();
  EXPECT_TRUE(std::isfinite(v) && v >= 0 && v < 1) << file << ": " << key << " = " << v;
  if (list.empty()) return;
  ASSERT_TRUE(j.contains(list)) << file << " has no " << list;
  for (const auto& e : j[list]) {
    if (e.contains("stable_below_mu_max")) continue;  // no boundary, nothing to estimate
    ASSERT_TRUE(e.contains(key) && e[key].is_number()) << file << ": an entry of " << list << " has no " << key << ": " << e.dump();
    const double w = e[key].get<double>();
    EXPECT_TRUE(std::isfinite(w) && w >= 0 && w <= v) << file << ": " << list << " " << key << " = " << w;
  }
}

// Issue 10: every result file of every scene kind carries error estimates (relative, finite,
// non-negative, below 1 at the reduced sizes of run_scene); summary files carry the largest.
void expect_error_estimates(const std::string& kind, const fs::path& out) {
  SCOPED_TRACE(kind + " in " + out.string());
  if (kind == "base_state") {
    for (const std::string c : {"u_error", "nu_error", "T_error"}) expect_error_column(out / "profile.csv", c);
    expect_error_field(out / "summary.json", "error", "cases");
  } else if (kind == "base_sweep") {
    expect_error_column(out / "sweep.csv", "error");
    expect_error_field(out / "summary.json", "error");
  } else if (kind == "dispersion") {
    expect_error_column(out / "dispersion.csv", "error");
    expect_error_field(out / "dominant.json", "error", "cases");
  } else if (kind == "eigenfunction") {
    expect_error_field(out / "modes.json", "error", "panels");
  } else if (kind == "neutral_curve") {
    for (const std::string c : {"error", "K_error"}) expect_error_column(out / "neutral_curve.csv", c);
    // The reduced run (nubar 0.05-0.09) has no switch: the header, and any rows
    // (NeutralCurveSwitchErrorBoundsItsTrueError has one).
    for (const std::string c : {"error", "along_error"}) expect_error_column(out / "switches.csv", c, 1.0, false, 0);
    expect_error_field(out / "summary.json", "error", "cases");
  } else if (kind == "contour_map") {
    expect_error_column(out / "contour_map.csv", "error");
    expect_error_column(out / "contour_map.csv", "growth_error", HUGE_VAL);  // absolute, on Re Omega
    expect_error_field(out / "summary.json", "error");
  } else if (kind == "critical_point") {
    expect_error_field(out / "critical.json", "error");
  } else if (kind == "convergence") {
    // The true error against the reference: any size at the reduced N (Orr-Sommerfeld at N = 24
    // is 2 off, a coarse grid's branch), finite and non-negative.
    expect_error_column(out / "convergence.csv", "error", HUGE_VAL);
  } else if (kind == "sensitivity") {
    expect_error_column(out / "families.csv", "error");
    expect_error_field(out / "summary.json", "error", "families");
    expect_error_field(out / "summary.json", "error", "movement");
    for (const std::string c : {"error", "K_error"}) expect_error_column(out / "reference.csv", c);
    for (const std::string c : {"error", "along_error", "gradient_error"}) expect_error_column(out / "movement.csv", c);
    // sensitivity.csv: the header (steps = 0 writes no rows; yaml/sensitivity.yaml's own run has them).
    expect_error_column(out / "sensitivity.csv", "error", 1.0, true, 0);
  } else if (kind == "wavenumber_curve") {
    expect_error_column(out / "neutral_curve.csv", "error");
    expect_error_field(out / "critical.json", "error");
    expect_error_field(out / "summary.json", "error");
  } else {
    ADD_FAILURE() << "no error-estimate expectation for scene kind " << kind;
  }
}

}  // namespace

TEST(Scenes, EveryYamlRunsAndWritesItsFiles) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(NEUTRAL_SOURCE_DIR) / "yaml")) {
    if (entry.path().extension() != ".yaml") continue;
    const SceneInput in = read_scene(entry.path().string(), {});
    const std::string stem = entry.path().stem().string();
    const fs::path out = run_scene(stem);
    ASSERT_TRUE(kFiles.count(in.kind)) << "no expectation for scene kind " << in.kind;
    for (const auto& f : kFiles.at(in.kind)) EXPECT_TRUE(fs::exists(out / f)) << stem << ": " << f;
    expect_error_estimates(in.kind, out);
    ++n;
  }
  EXPECT_GE(n, 8);
}

// figure2.yaml: profile.csv has a leading e_w column (two wall conditions), then Y,u,nu,T; the
// summary's A equals a direct solve at the same N.
TEST(Scenes, BaseStateOutputsMatchTheLibrary) {
  const fs::path out = run_scene("figure2");
  EXPECT_EQ(first_line(out / "profile.csv"), "e_w,Y,u,nu,T,u_error,nu_error,T_error");
  nlohmann::json j;
  std::ifstream(out / "summary.json") >> j;
  ASSERT_EQ(j["cases"].size(), 2u);
  granular::GranularChannel problem;
  const BaseSystem s(problem, make_chebyshev_grid(32));
  const BaseState st = solve_base_state(s, nc::testing::granular_params(0.15, 33.3, 0.5));
  EXPECT_NEAR(j["cases"][0]["A"].get<double>(), st.p[granular::kA], 1e-9);
  for (const char* key : {"A", "nubar", "width", "ubar", "flux", "e_w", "e_p", "N", "residual"})
    EXPECT_TRUE(j["cases"][0].contains(key)) << key;

  const fs::path one = run_scene("figure2", "--set wall.e_w=0.97");
  EXPECT_EQ(first_line(one / "profile.csv"), "Y,u,nu,T,u_error,nu_error,T_error");
  std::ifstream(one / "summary.json") >> j;
  EXPECT_EQ(j["cases"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["e_w"].get<double>(), 0.97);
}

// Issue 10, item 4: discretization.N = 500 is inside the documented range (8..2000) and runs:
// before the Newton tolerance became relative to the row scale, every Chebyshev N >= 300 failed
// with "last residual 0.000000". The A it writes is N = 160's to 1e-9 (measured 6e-11).
TEST(Scenes, FigureTwoRunsAtN500) {
  const fs::path out = run_scene("figure2", "--set discretization.N=500 --set wall.e_w=0.97 --set output.plot=false");
  nlohmann::json j;
  std::ifstream(out / "summary.json") >> j;
  EXPECT_EQ(j["N"], 500);
  granular::GranularChannel problem;
  const BaseSystem s(problem, make_chebyshev_grid(160));
  const BaseState st = solve_base_state(s, nc::testing::granular_params(0.15, 33.3, 0.97));
  EXPECT_NEAR(j["A"].get<double>(), st.p[granular::kA], 1e-9 * st.p[granular::kA]);
}

// Issue 10, items 1 and 2: every base-state summary value carries a relative error estimate
// (re-converged on 1.5 N), and discretization.tolerance raises N until they meet it. figure 4's
// e_w = 0.97 case at the scene's N = 48 is off by 3.3e-4 in A (1.972667 against 1.9720232 at
// N = 160) and its estimate says 6.5e-4; with tolerance 1e-6 the tool picks N = 108 (48, 72,
// 108) and A is N = 160's to 1.5e-8 (measured), asserted to 1e-6.
TEST(Scenes, BaseStateToleranceChoosesN) {
  granular::GranularChannel problem;
  const BaseSystem ref(problem, make_chebyshev_grid(160));
  const double A160 = solve_base_state(ref, nc::testing::granular_params(0.15, 66, 0.97)).p[granular::kA];
  nlohmann::json j;
  const fs::path fixed = run_scene("figure4", "--set wall.e_w=0.97 --set discretization.N=48 --set output.plot=false");
  std::ifstream(fixed / "summary.json") >> j;
  const double true_error = std::abs(j["A"].get<double>() - A160) / A160;
  EXPECT_GE(j["A_error"].get<double>(), true_error);
  EXPECT_LE(j["A_error"].get<double>(), 100 * true_error);
  for (const char* key : {"A_error", "ubar_error", "flux_error", "u_center_error", "nu_wall_error", "T_wall_error", "error", "N_check"})
    EXPECT_TRUE(j.contains(key)) << key;
  // profile.csv's <field>_error at each node, relative to the field's largest value: per field,
  // the largest estimate over the nodes against the largest true error (N = 160 interpolated).
  {
    const BaseState st160 = solve_base_state(ref, nc::testing::granular_params(0.15, 66, 0.97));
    const auto q160 = nodal_fields(ref, st160);
    const auto rows = read_csv(fixed / "profile.csv");
    const auto fields = problem.fields();
    for (int f : profile_field_indices(problem)) {
      const std::string name = fields[f].name;
      const Eigen::VectorXd fine = Eigen::Map<const Eigen::VectorXd>(q160[f].data(), q160[f].size());
      const double scale = fine.cwiseAbs().maxCoeff();
      double est = 0, truth = 0;
      for (const auto& r : rows) {
        est = std::max(est, cell(r, name + "_error"));
        truth = std::max(truth, std::abs(cell(r, name) - interpolate(ref.grid(), fine, cell(r, "Y"))) / scale);
      }
      std::printf("profile %s at N = 48 (C, e_w 0.97): largest estimate %.2e, true %.2e\n", name.c_str(), est, truth);
      EXPECT_GE(est, truth) << name;
      EXPECT_LE(est, 100 * truth) << name;
    }
  }
  const fs::path tol = run_scene("figure4", "--set wall.e_w=0.97 --set discretization.N=48 --set discretization.tolerance=1e-6 --set output.plot=false");
  std::ifstream(tol / "summary.json") >> j;
  EXPECT_GT(j["N"].get<int>(), 48);
  EXPECT_LE(j["error"].get<double>(), 1e-6);
  EXPECT_NEAR(j["A"].get<double>(), A160, 1e-6 * A160);
}

TEST(Scenes, SweepHeader) {
  const fs::path out = run_scene("figure5");
  // The error columns (issue 10, item 1) come after the original five.
  EXPECT_EQ(first_line(out / "sweep.csv"), "width,nubar,A,ubar,flux,A_error,ubar_error,flux_error,error");
  nlohmann::json j;
  std::ifstream(out / "summary.json") >> j;
  EXPECT_TRUE(j.contains("error"));
  EXPECT_TRUE(j["cases"][0].contains("ubar_max_error"));
  // N = 32 over figure 5's sweeps: measured 1.1e-2 (A at width 66, nubar 0.53: the dense core);
  // N = 48 (the scene's own): 2.0e-5.
  EXPECT_LT(j["error"].get<double>(), 0.05);
  // The maxima of figure 5 at width 20 and 66 (N = 32), stored from main at 8322e97 (before
  // the sweep became an engine call, base_sweep.hpp): the vertex and its samples' estimate.
  ASSERT_EQ(j["cases"].size(), 4u);
  const nlohmann::json& w20 = j["cases"][0];
  const nlohmann::json& w66 = j["cases"][3];
  EXPECT_EQ(w20["points"], 19);
  EXPECT_EQ(w66["points"], 35);
  expect_digits(w20["ubar_max"].get<double>(), 2.86241504062919, "ubar_max at width 20");
  expect_digits(w20["ubar_argmax_nubar"].get<double>(), 0.20121764171559092, "ubar_argmax_nubar at width 20");
  expect_digits(w20["flux_max"].get<double>(), 0.8480693753786573, "flux_max at width 20");
  expect_digits(w20["flux_argmax_nubar"].get<double>(), 0.39406421308961037, "flux_argmax_nubar at width 20");
  expect_digits(w66["ubar_max"].get<double>(), 11.545690632851684, "ubar_max at width 66");
  expect_digits(w66["flux_argmax_nubar"].get<double>(), 0.37873228790440044, "flux_argmax_nubar at width 66");
  EXPECT_NEAR(w66["flux_max_error"].get<double>(), 0.0024305130982154987, 1e-6 * 0.0024305130982154987);
}

// figure7.yaml: the dispersion table's header and the dominant mode's keys; the refined K lies
// inside the scanned range and matches the stability layer called directly.
TEST(Scenes, DispersionOutputs) {
  const fs::path out = run_scene("figure7", "--set wall.e_w=0.5");
  EXPECT_EQ(first_line(out / "dispersion.csv"), "K,symmetry,rank,growth,frequency,speed,error,confirmed");
  nlohmann::json j;
  std::ifstream(out / "dominant.json") >> j;
  for (const char* key : {"K", "growth", "frequency", "speed", "symmetry", "error", "K_error", "growth_error", "speed_error",
                          "confirmed"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["confirmed"].get<bool>());
  EXPECT_LT(j["error"].get<double>(), 1e-6);  // Chebyshev N = 64 at point A: measured below 1e-7
  EXPECT_EQ(j["symmetry"], "S");
  // The scene's refined optimum is the stability layer's, called directly at the scene's N.
  granular::GranularChannel problem;
  const StabilityPoint pt(problem, make_chebyshev_grid(64), nc::testing::granular_params(0.15, 33.3, 0.5));
  std::vector<double> Ks;
  for (int k = 0; k < 12; ++k) Ks.push_back(0.05 + (4 - 0.05) * k / 11);
  const Maximum m = dominant_mode(pt.dispersion(), Ks);
  EXPECT_NEAR(j["K"].get<double>(), m.mode.K, 1e-6);
  EXPECT_NEAR(j["growth"].get<double>(), m.mode.growth(), 1e-9);
  EXPECT_NEAR(j["speed"].get<double>(), -j["frequency"].get<double>() / j["K"].get<double>(), 1e-12);
}

// figure14.yaml at n_X = n_Y = 21 (run_scene): growth, speed and class of the six panels'
// modes and the first value of the density table, stored from main at 33a4f0e.
TEST(Scenes, EigenfunctionHeader) {
  const fs::path out = run_scene("figure14");
  EXPECT_EQ(first_line(out / "eigenfunction.csv"), "panel,X,Y,nu");
  const nlohmann::json j = read_json(out / "modes.json");
  const double growth[] = {0.08000947199897111, 0.05870291932382748, 0.0857580016934252,
                           0.11892458742220345, 1.8201131292806092,  2.0235013316380965};
  const double speed[] = {7.173337175422732, 6.954241069388228, 1.0406115777207188,
                          1.6900835925562683, 10.791793795427749, 10.347374320886724};
  ASSERT_EQ(j["panels"].size(), 6u);
  for (size_t i = 0; i < 6; ++i) {
    expect_digits(j["panels"][i]["growth"].get<double>(), growth[i], "growth of panel " + std::to_string(i));
    expect_digits(j["panels"][i]["speed"].get<double>(), speed[i], "speed of panel " + std::to_string(i));
    EXPECT_EQ(j["panels"][i]["symmetry"], i < 4 ? "S" : "A") << i;
  }
  const auto rows = read_csv(out / "eigenfunction.csv");
  ASSERT_EQ(rows.size(), 6u * 21 * 21);
  expect_digits(cell(rows[0], "nu"), 0.1856790256, "nu at panel 0, X = 0, Y = -1/2");
}

// figure6.yaml reduced (run_scene: nubar 0.05 to 0.09, N = 32, n_K = 20): one symmetric
// finite-K branch, no switch; the ends stored from main at 33a4f0e. The number of rows is the
// step control's (7 at 33a4f0e, 4 since LOCA's first step uses the tangent): at least 3, no
// step above max_step = 0.02.
TEST(Scenes, NeutralCurveHeaders) {
  const fs::path out = run_scene("figure6");
  // The boundary's gradient (issue 13) is appended: the material and wall parameters, then the
  // curve's own slope.
  EXPECT_EQ(first_line(out / "neutral_curve.csv"),
            "nubar,width,d_over_delta,K,frequency,speed,symmetry,branch,onset,error,K_error,"
            "dwidth_de_p,dwidth_dphi,dwidth_dalpha,dwidth_dnu_m,dwidth_de_w,dwidth_dnubar");
  EXPECT_EQ(first_line(out / "switches.csv"),
            "nubar,width,d_over_delta,from_branch,to_branch,from_symmetry,to_symmetry,K_from,K_to,error,along_error,"
            "dnubar_de_p,dwidth_de_p,dnubar_dphi,dwidth_dphi,dnubar_dalpha,dwidth_dalpha,dnubar_dnu_m,dwidth_dnu_m,"
            "dnubar_de_w,dwidth_de_w");
  const auto rows = read_csv(out / "neutral_curve.csv");
  ASSERT_GE(rows.size(), 3u);
  for (size_t i = 1; i < rows.size(); ++i)
    EXPECT_LE(cell(rows[i], "nubar") - cell(rows[i - 1], "nubar"), 0.02 + 1e-12) << "row " << i;
  EXPECT_TRUE(read_csv(out / "switches.csv").empty());
  expect_digits(cell(rows.front(), "width"), 33.37804173, "width at nubar 0.05");
  expect_digits(cell(rows.front(), "K"), 0.8018352646, "K at nubar 0.05");
  expect_digits(cell(rows.front(), "frequency"), -3.409167418, "frequency at nubar 0.05");
  expect_digits(cell(rows.back(), "nubar"), 0.09, "last nubar");
  // At nubar 0.09: solve_critical_point alone (N = 32, residual 4e-14) gives 26.4817366204 and
  // 4.9889457961; 33a4f0e's 26.48173658 and 4.988945788 were LOCA's at |F| <= 1e-9 (1.5e-9 off).
  expect_digits(cell(rows.back(), "width"), 26.48173662, "width at nubar 0.09");
  expect_digits(cell(rows.back(), "speed"), 4.988945796, "speed at nubar 0.09");
  for (const auto& r : rows) EXPECT_EQ(r.at("symmetry") + r.at("branch") + r.at("onset"), "S0finite-K");
}

// contour_map.yaml reduced (run_scene: a 2 x 2 grid, n_K = 8, N = 32): the dominant growth at
// each point, stored from main at 33a4f0e; only (nubar 0.4, d/Delta 0.04) is unstable.
TEST(Scenes, ContourMapHeader) {
  const fs::path out = run_scene("contour_map");
  EXPECT_EQ(first_line(out / "contour_map.csv"), "nubar,width,d_over_delta,growth,K,symmetry,error,growth_error");
  const auto rows = read_csv(out / "contour_map.csv");
  ASSERT_EQ(rows.size(), 4u);
  const double growth[] = {-0.0001314274231, 0.0425393312, -6.828186545e-05, -0.0001029361908};
  const double K[] = {0.01, 0.1657259534, 0.01, 0.01};
  // Digits below round-off are not pinned: a growth near zero (the long-wave points at K =
  // 0.01) to the eigenvalues' round-off floor 1e-15 N^2 = 1e-12 (N = 32) absolute, and K at a
  // maximum over K, where the growth is flat, to 1e-7 relative: a change of the growth in its
  // last digits moves the maximiser by the square root of it (the closures by series in nu,
  // same formulas, moved point 1's K by 1.2e-9 and point 2's growth by 3.9e-13).
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(cell(rows[i], "growth"), growth[i], std::max(1e-9 * std::abs(growth[i]), 1e-15 * 32 * 32)) << "growth at point " << i;
    EXPECT_NEAR(cell(rows[i], "K"), K[i], 1e-7 * K[i]) << "K at point " << i;
  }
}

// yaml/orr_sommerfeld.yaml: critical.json under the problem's own names, Orszag's digits.
TEST(Scenes, OrrSommerfeldCriticalJson) {
  const fs::path out = run_scene("orr_sommerfeld");
  nlohmann::json j;
  std::ifstream(out / "critical.json") >> j;
  EXPECT_NEAR(j["Re"].get<double>(), 5772.22, 0.005);
  EXPECT_NEAR(j["alpha"].get<double>(), 1.02056, 0.00005);
  EXPECT_NEAR(j["c"].get<double>(), 0.264, 0.0005);
  // Re is its only parameter: no material or wall parameter, so no gradient keys (issue 13).
  for (const auto& [key, value] : j.items()) EXPECT_NE(key.rfind("dRe_d", 0), 0u) << key;
}

// yaml/rayleigh_benard.yaml: the critical point's gradient in Pr, dRa_dPr, is zero (the onset
// is stationary, Ra_c = 1707.762 for every Pr: Chandrasekhar 1961, section 15).
TEST(Scenes, RayleighBenardCriticalJsonHasTheGradientInPr) {
  const fs::path out = run_scene("rayleigh_benard");
  nlohmann::json j;
  std::ifstream(out / "critical.json") >> j;
  EXPECT_NEAR(j["Ra"].get<double>(), 1707.762, 0.001);
  ASSERT_TRUE(j.contains("dRa_dPr"));
  EXPECT_LT(std::abs(j["dRa_dPr"].get<double>()), 1e-6);
}

// The neutral curves of the verification scenes: CSV headers in the problems' own names, and
// critical.json with the published critical points (Orszag 1971: Re_c = 5772.22, alpha_c =
// 1.02056, c = 0.264; Reid & Harris 1958: Ra_c = 1707.762, k_c = 3.1163).
TEST(Scenes, WavenumberCurves) {
  const fs::path os = run_scene("orr_sommerfeld_curve");
  EXPECT_EQ(first_line(os / "neutral_curve.csv"), "alpha,Re,omega,c,branch,growth,error,error_of");
  std::ifstream fo(os / "critical.json");
  const auto jo = nlohmann::json::parse(fo);
  EXPECT_NEAR(jo["Re"].get<double>(), 5772.22, 0.005);
  EXPECT_NEAR(jo["alpha"].get<double>(), 1.02056, 0.00005);
  EXPECT_NEAR(jo["c"].get<double>(), 0.264, 0.0005);
  std::ifstream so(os / "summary.json");
  const auto s = nlohmann::json::parse(so);
  EXPECT_EQ(s["folds"].size(), 1u);
  EXPECT_LT(s["max_abs_dense_growth"].get<double>(), 1e-9);
  const fs::path rb = run_scene("rayleigh_benard_curve");
  EXPECT_EQ(first_line(rb / "neutral_curve.csv"), "k,Ra,omega,c,branch,growth,error,error_of");
  std::ifstream fr(rb / "critical.json");
  const auto jr = nlohmann::json::parse(fr);
  EXPECT_NEAR(jr["Ra"].get<double>(), 1707.762, 0.001);
  EXPECT_NEAR(jr["k"].get<double>(), 3.1163, 0.0001);
}

// convergence.yaml and convergence_orr_sommerfeld.yaml reduced (run_scene: Chebyshev 24, 40;
// fd4 40): the critical value of each row, stored from main at 33a4f0e. Orr-Sommerfeld at
// Chebyshev N = 40 is Re_c = 5772.234 (Orszag: 5772.22); fd4 at N = 40 is far off (17177).
TEST(Scenes, ConvergenceHeader) {
  const fs::path out = run_scene("convergence");
  EXPECT_EQ(first_line(out / "convergence.csv"), "method,N,seconds,K,mu,frequency,error");
  auto expect_rows = [](const fs::path& csv, const std::vector<std::pair<std::string, double>>& mu) {
    const auto rows = read_csv(csv);
    ASSERT_EQ(rows.size(), mu.size()) << csv;
    for (size_t i = 0; i < mu.size(); ++i) {
      EXPECT_EQ(rows[i].at("method") + "," + rows[i].at("N"), mu[i].first) << csv;
      expect_digits(cell(rows[i], "mu"), mu[i].second, csv.string() + " row " + mu[i].first);
    }
  };
  expect_rows(out / "convergence.csv", {{"chebyshev,24", 28.66544875}, {"chebyshev,40", 28.66516602}, {"fd4,40", 28.71038898}});
  const fs::path os = run_scene("convergence_orr_sommerfeld");
  expect_rows(os / "convergence.csv", {{"chebyshev,24", 6146.971895}, {"chebyshev,40", 5772.233961}, {"fd4,40", 17176.93047}});
}

// yaml/rayleigh_benard_convergence.yaml reduced (run_scene: Chebyshev 24, 40; fd4 40): a
// convergence table in Ra (issue 12: solve_for took only Re, width, nubar). Chebyshev gives
// Reid & Harris's Ra_c = 1707.762 to its digits (1707.761777); fd4 at N = 40 1707.760408.
TEST(Scenes, RayleighBenardConvergenceInRa) {
  const auto rows = read_csv(run_scene("rayleigh_benard_convergence") / "convergence.csv");
  ASSERT_EQ(rows.size(), 3u);
  for (size_t i = 0; i < 2; ++i) EXPECT_NEAR(cell(rows[i], "mu"), 1707.762, 0.001) << i;
  expect_digits(cell(rows[1], "mu"), 1707.761777, "Chebyshev N = 40");
  expect_digits(cell(rows[2], "mu"), 1707.760408, "fd4 N = 40");
  EXPECT_NEAR(cell(rows[2], "error"), 9.3e-7, 0.1e-7);
}

// --keys --problem NAME prints that problem's schema: the parameter-naming keys offer its
// parameters (plane Poiseuille: Re only), and a granular default it lacks makes a key required.
TEST(Scenes, KeysPerProblem) {
  const std::string out = (fs::temp_directory_path() / "neutral_keys_plane_poiseuille.txt").string();
  const std::string cmd = std::string(NEUTRAL_BINARY) + " --keys --problem plane_poiseuille > " + out;
  ASSERT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 0);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("state.Re = 5772.22"), std::string::npos) << text;
  EXPECT_NE(text.find("critical.solve_for = (required)  [solve_for is a parameter of problem plane_poiseuille, one of Re]"),
            std::string::npos);
  // One parameter: a boundary in two parameters does not apply, and --keys says why.
  EXPECT_NE(text.find("scene: neutral_curve - "), std::string::npos);
  EXPECT_NE(text.find("  does not apply to problem plane_poiseuille: a boundary traced in one parameter while solving for "
                      "another needs 2 parameters and the problem has 1 (Re)"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("neutral.along"), std::string::npos);
  // The axes of a contour map and the eigenfunction's field offer the problem's own names.
  EXPECT_NE(text.find("map.x = alpha  [x is a parameter, derived column or the wavenumber of problem plane_poiseuille, one of "
                      "Re, alpha]"),
            std::string::npos);
  EXPECT_NE(text.find("eigenfunction.field = u  [field is a field of problem plane_poiseuille, one of u, v, p]"), std::string::npos);
  const std::string bad = std::string(NEUTRAL_BINARY) + " --keys --problem plane_poiseulle > /dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 2);
}

// rayleigh_benard.yaml at its own N = 32: Ra_c = 1707.762, k_c = 3.1163 (Reid & Harris 1958),
// stationary; the stored digits from main at 33a4f0e are 1707.7617771047, 3.1163235548.
TEST(Scenes, RayleighBenardCriticalJson) {
  const nlohmann::json j = read_json(run_scene("rayleigh_benard") / "critical.json");
  EXPECT_NEAR(j["Ra"].get<double>(), 1707.762, 0.001);
  EXPECT_NEAR(j["k"].get<double>(), 3.1163, 0.0001);
  expect_digits(j["Ra"].get<double>(), 1707.7617771047328, "Ra");
  expect_digits(j["k"].get<double>(), 3.1163235548211228, "k");
  EXPECT_LT(std::abs(j["frequency"].get<double>()), 1e-12);
  EXPECT_EQ(j["symmetry"], "S");
}

// sensitivity.yaml reduced (run_scene: nubar 0.08 to 0.1, mu 15 to 40, e_p 0.95 and 1, e_w 0.5,
// steps 0): e_p = 0.95 and e_w = 0.5 are the same curve (the scene's own values), the same rows
// in each (5 each at 33a4f0e, 3 since LOCA's first step uses the tangent), its width at nubar
// 0.1 stored from main at 33a4f0e; at e_p = 1 no boundary lies below
// mu_max = 40 (section 5 of the paper: e_p = 1 stable at every width tried), largest growth
// there -5.863e-4.
TEST(Scenes, SensitivityFamilies) {
  const fs::path out = run_scene("sensitivity");
  const auto rows = read_csv(out / "families.csv");
  ASSERT_TRUE(rows.size() >= 4 && rows.size() % 2 == 0) << rows.size();
  for (const auto& r : rows) EXPECT_NE(r.at("value"), "1");
  const size_t half = rows.size() / 2;  // e_p = 0.95 rows, then e_w = 0.5 rows
  for (size_t i = 0; i < half; ++i) {
    EXPECT_EQ(rows[i].at("parameter") + rows[half + i].at("parameter"), "e_pe_w");
    EXPECT_EQ(rows[i].at("width"), rows[half + i].at("width")) << "row " << i;
  }
  expect_digits(cell(rows[half - 1], "nubar"), 0.1, "e_p = 0.95, last nubar");
  expect_digits(cell(rows[half - 1], "width"), 26.24178298, "e_p = 0.95, width at nubar 0.1");
  expect_digits(cell(rows.back(), "width"), 26.24178298, "e_w = 0.5, width at nubar 0.1");
  const nlohmann::json j = read_json(out / "summary.json");
  ASSERT_EQ(j["families"].size(), 3u);
  EXPECT_TRUE(j["families"][1]["stable_below_mu_max"].get<bool>());
  expect_digits(j["families"][1]["largest_growth_at_mu_max"].get<double>(), -0.0005863039770986878, "e_p = 1 growth");
  EXPECT_TRUE(read_csv(out / "sensitivity.csv").empty());

  // The reference curve (e_p 0.95, e_w 0.5) is the e_p = 0.95 family, and its most stable
  // point in nubar 0.08-0.1 the end at 0.08 (the S branch narrows to 0.1023): it stays there
  // (dnubar_dp = 0) and its width moves by dwidth/de_p, which must be the central difference of
  // two independent critical points at e_p = 0.95 -+ 1e-4 (N = 32). The width grows steeply
  // towards e_p = 1 (no boundary there): at h = 1e-3 the h^2 term was 2.4e-4 relative.
  const auto ref = read_csv(out / "reference.csv");
  ASSERT_EQ(ref.size(), half);
  expect_digits(cell(ref.back(), "width"), 26.24178298, "reference width at nubar 0.1");
  const auto mv = read_csv(out / "movement.csv");
  ASSERT_EQ(mv.size(), 5u);  // most_stable, per e_p, phi, alpha, nu_m, e_w
  const auto& ep = mv[0];
  EXPECT_EQ(ep.at("point") + " " + ep.at("kind") + " " + ep.at("parameter"), "most_stable edge e_p");
  EXPECT_EQ(cell(ep, "dnubar_dp"), 0.0);
  expect_digits(cell(ep, "width"), cell(ref.front(), "width"), "most stable width");
  granular::GranularChannel problem;
  const Symmetry s = Symmetry::Symmetric;
  auto width_at = [&](double e_p) {
    std::vector<double> p = nc::testing::granular_params(0.08, cell(ref.front(), "width"), 0.5);
    p[granular::kEp] = e_p;
    const NeutralPoint np = solve_critical_point(problem, make_chebyshev_grid(32), p, granular::kWidth, cell(ref.front(), "K"), &s);
    EXPECT_TRUE(np.converged) << np.message;
    return np.mu;
  };
  const double central = (width_at(0.9501) - width_at(0.9499)) / 2e-4;
  EXPECT_NEAR(cell(ep, "dwidth_dp"), central, 1e-5 * std::abs(central));
  // Its gradient_error against the true error: the same gradient at Chebyshev N = 96 (issue 10,
  // item 5: bounds it, within a factor 100).
  std::vector<double> p = nc::testing::granular_params(0.08, cell(ref.front(), "width"), 0.5);
  const NeutralPoint np96 = solve_critical_point(problem, make_chebyshev_grid(96), p, granular::kWidth, cell(ref.front(), "K"), &s);
  ASSERT_TRUE(np96.converged) << np96.message;
  const BoundaryGradient g96 = critical_point_gradient(problem, make_chebyshev_grid(96), np96, granular::kWidth, {granular::kEp});
  ASSERT_TRUE(g96.converged) << g96.message;
  const double true_error = std::abs(cell(ep, "dwidth_dp") - g96.dmu_dp[0]) / std::abs(g96.dmu_dp[0]);
  std::printf("dwidth/de_p at nubar 0.08, N = 32: %.10g, N = 96: %.10g; gradient_error %.2e, true %.2e\n",
              cell(ep, "dwidth_dp"), g96.dmu_dp[0], cell(ep, "gradient_error"), true_error);
  EXPECT_GE(cell(ep, "gradient_error"), true_error);
  EXPECT_LE(cell(ep, "gradient_error"), 100 * true_error);
  EXPECT_NEAR(cell(ep, "width_shift"), 0.01 * cell(ep, "dwidth_dp"), 1e-12 * std::abs(central));
  // prediction.csv: the reference moved to e_p = 1 and e_w = 0.5 (no move: the scene's e_w).
  const auto pr = read_csv(out / "prediction.csv");
  ASSERT_EQ(pr.size(), 3 * half);  // e_p 0.95, 1.0; e_w 0.5
  expect_digits(cell(pr[half], "width"), cell(ref.front(), "width") + 0.05 * cell(ref.front(), "dwidth_de_p"), "e_p = 1 prediction");
  expect_digits(cell(pr[2 * half], "width"), cell(ref.front(), "width"), "e_w = 0.5 prediction");
}

// discretization.tolerance in base_sweep, dispersion and critical_point (issue 10, item 2): N
// raised by 1.5 from the scene's value until the largest estimate meets it, the N used
// written; exit 1 naming the N reached where N = 300 cannot. Numbers measured on this machine:
// the sweep (width 33.3, nubar 0.1-0.2) from N = 16 stops at N = 36 (largest row error
// 8.8e-7); figure 7's dominant mode (e_w 0.5) from N = 24 at N = 54 (8.1e-8); the critical
// width at nubar 0.15 with 4th-order fd from N = 40 at N = 136 (K's error 5.3e-4; the width's
// estimate 1.0e-4 against a true error 2.8e-5 from 28.665166, docs/accuracy.md); the
// Orr-Sommerfeld point stalls near 2.4e-9 (round-off of the 4th-order operator), so 1e-15
// fails at N = 300.
// sensitivity.yaml reduced as above but with the most stable point continued (sensitivity.steps
// = 2 over e_p = 0.95 and 1; e_w's one value 0.5 is one point; near nubar 0.3 in windows of
// -+0.03, mu_max 60, no gradient): at e_p = 0.95 (and e_w = 0.5, the same curve) the maximum
// is the switch at nubar 0.3039193804, width 59.74877306 (estimate 0.336 at N = 32); at
// e_p = 1 no boundary below width 60 (stable, largest growth there -1.1215e-3). Stored from
// main at 8322e97, before the continuation became an engine call (most_stable.hpp).
TEST(Scenes, SensitivityContinuesTheMostStablePoint) {
  const fs::path out = run_scene("sensitivity", "--set neutral.mu_max=60 --set sensitivity.steps=2 --set sensitivity.near=0.3 "
                                                "--set sensitivity.window=0.03 --set sensitivity.gradient=false");
  const auto rows = read_csv(out / "sensitivity.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].at("kind"), "switch");
  EXPECT_EQ(rows[2].at("parameter") + rows[2].at("kind") + rows[2].at("width"), "e_wswitch" + rows[0].at("width"));
  expect_digits(cell(rows[0], "nubar"), 0.3039193804, "most stable nubar at e_p = 0.95");
  expect_digits(cell(rows[0], "width"), 59.74877306, "most stable width at e_p = 0.95");
  // The largest row estimate of the window's trace (relative in width), at N = 32: the long-wave
  // row at nubar 0.30416 just past the switch, where the curve falls by 2500 per unit nubar and
  // N = 32 does not resolve it (N = 48 and 64 give 2e-4 and 1e-7 there). It was 0.3357957978
  // before the long-wave chord rule (tracer_long_wave.cpp) added rows off the switch. The row
  // is where LOCA's step path puts it, and the estimate changes fast along the curve there: it
  // is reproducible to about 1e-7 only (measured: 0.3479393824 before the closures by series in
  // nu and LOCA's Jacobian by back-substitution, 0.3479393831 with both; on the long-wave
  // variant, branch nullvec2, 0.3357958061 / 0.3357957569 / 0.3357957862 across the same two
  // changes; the solved most stable point unchanged to 1e-9), so 1e-6 relative.
  EXPECT_NEAR(cell(rows[0], "error"), 0.3479393831, 1e-6 * 0.3479393831) << "its estimate";
  // At N = 32 the long-wave expansion degenerates near nubar 0.3102 (a4 not finite; at N = 48
  // and 64 the curve is smooth there): the window's trace stops and says so, the most stable
  // point, before it, is kept.
  EXPECT_NE(read_json(out / "summary.json")["most_stable"][0].value("stopped", "").find("long-wave branch"), std::string::npos);
  EXPECT_EQ(rows[1].at("kind"), "stable");
  EXPECT_EQ(rows[1].at("width"), "");
  const nlohmann::json j = read_json(out / "summary.json");
  ASSERT_EQ(j["most_stable"].size(), 3u);
  expect_digits(j["most_stable"][0]["width"].get<double>(), 59.748773059553876, "summary width at e_p = 0.95");
  EXPECT_TRUE(j["most_stable"][1]["stable_below_mu_max"].get<bool>());
  expect_digits(j["most_stable"][1]["largest_growth_at_mu_max"].get<double>(), -0.0011215436910999347, "growth at e_p = 1");
}

TEST(Scenes, ToleranceChoosesNForSweepDispersionAndCriticalPoint) {
  auto json = [](const fs::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
  };
  const fs::path sweep = run_scene("figure5", "--set state.width=33.3 --set sweep.from=0.1 --set sweep.to=0.2 --set sweep.max_step=0.05 "
                                              "--set discretization.N=16 --set discretization.tolerance=1e-6 --set output.plot=false");
  const auto s = json(sweep / "summary.json");
  EXPECT_EQ(s["N"].get<int>(), 36);
  EXPECT_LE(s["error"].get<double>(), 1e-6);
  EXPECT_EQ(s["tolerance"].get<double>(), 1e-6);

  const fs::path disp = run_scene("figure7", "--set wall.e_w=0.5 --set dispersion.n_K=8 --set discretization.N=24 "
                                             "--set discretization.tolerance=1e-5 --set output.plot=false");
  const auto d = json(disp / "dominant.json");
  EXPECT_EQ(d["N"].get<int>(), 54);
  EXPECT_LE(d["error"].get<double>(), 1e-5);

  const fs::path yaml = fs::temp_directory_path() / "neutral_scene_tolerance_fd_critical.yaml";
  std::ofstream(yaml) << "scene: critical_point\nproblem: granular_channel\nwall: {e_w: 0.5}\n"
                         "state: {nubar: 0.15, width: 28.7}\ncritical: {solve_for: width, K: 0.62, symmetry: S}\n"
                         "discretization: {method: fd, fd_order: 4, N: 40}\n";
  const fs::path out = fs::temp_directory_path() / "neutral_scene_tolerance_fd_critical";
  fs::remove_all(out);
  const std::string cmd = std::string(NEUTRAL_BINARY) + " " + yaml.string() + " --out " + out.string() +
                          " --set discretization.tolerance=1e-3 > " + out.string() + ".log 2>&1";
  ASSERT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 0) << cmd;
  const auto c = json(out / "critical.json");
  EXPECT_EQ(c["N"].get<int>(), 136);
  EXPECT_LE(c["error"].get<double>(), 1e-3);
  EXPECT_NEAR(c["width"].get<double>(), 28.665166, 28.665166 * c["width_error"].get<double>());

  const fs::path bad = fs::temp_directory_path() / "neutral_scene_tolerance_not_met";
  fs::remove_all(bad);
  const std::string log = bad.string() + ".log";
  const std::string cmd2 = std::string(NEUTRAL_BINARY) + " " + NEUTRAL_SOURCE_DIR + "/yaml/orr_sommerfeld.yaml --out " +
                           bad.string() + " --set discretization.N=216 --set discretization.tolerance=1e-15 > " + log + " 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(cmd2.c_str())), 1) << cmd2;
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("discretization.tolerance = 1e-15 not met"), std::string::npos) << text;
  // 1e-15 is below the round-off floor of every grid from N = 216 (1e-15 N^2): refused there,
  // without tracing up to the cap 300 (tolerance_test.cpp has each scene).
  EXPECT_NE(text.find("discretization.N = 216"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(bad / "critical.json"));
}

// A traced switch carries its error (figure 6's S -> A switch, nubar 0.235-0.255 at N = 48;
// the reduced run of EveryYamlRunsAndWritesItsFiles has none): error and along_error finite,
// non-negative and below 1e-3 (measured 1.6e-5 and 5.0e-6). At N = 48 the switch goes to an A
// hump at K = 2.40 (51.230) where N = 64 finds the K = 4.94 hump first (49.192): the estimate
// is that of the branches traced, not of the audit's choice of branch (docs/accuracy.md).
TEST(Scenes, NeutralCurveSwitchCarriesItsError) {
  const fs::path out = run_scene("figure6", "--set neutral.from=0.235 --set neutral.to=0.255 --set discretization.N=48 "
                                            "--set neutral.mu_min=30 --set neutral.mu_max=60 --set output.plot=false");
  expect_error_column(out / "switches.csv", "error", 1e-3, false, 1);
  expect_error_column(out / "switches.csv", "along_error", 1e-3, false, 1);
  expect_error_column(out / "neutral_curve.csv", "error", 1e-3);
}

// Issue 12: a contour map in (alpha, Re), the wavenumber as an axis: yaml/orr_sommerfeld_map.yaml
// reduced (run_scene: alpha 0.98-1.06 in steps of 0.02, Re 5600 and 5800, N = 64). Its zero
// contour passes between Re = 5600 and 5800 at alpha = 1.02, around Orszag's (1971) critical
// point Re_c = 5772.22, alpha_c = 1.02056: stable everywhere at 5600, unstable at 5800 at
// alpha = 1.02 only (growth 4.652422208e-05, stored from this branch; growth_error 1.1e-11).
// Linear interpolation in Re at alpha = 1.02 gives 5773.27 (measured), within 2 of Orszag's: the
// growth's curvature in Re over the 200 between grid values.
TEST(Scenes, OrrSommerfeldContourMapInAlphaAndRe) {
  const fs::path out = run_scene("orr_sommerfeld_map");
  EXPECT_EQ(first_line(out / "contour_map.csv"), "alpha,Re,growth,symmetry,error,growth_error");
  const auto rows = read_csv(out / "contour_map.csv");
  ASSERT_EQ(rows.size(), 10u);
  double g56 = NAN, g58 = NAN;
  for (const auto& r : rows) {
    const double Re = cell(r, "Re"), alpha = cell(r, "alpha"), g = cell(r, "growth");
    const bool at_102 = std::abs(alpha - 1.02) < 1e-9;
    if (Re < 5700) {
      EXPECT_LT(g, 0) << "alpha " << alpha << ", Re " << Re;
      if (at_102) g56 = g;
    } else {
      EXPECT_EQ(g > 0, at_102) << "alpha " << alpha << ", Re " << Re << ", growth " << g;
      if (at_102) g58 = g;
    }
    EXPECT_EQ(r.at("symmetry"), "S");
  }
  EXPECT_NEAR(g58, 4.652422208e-05, 1e-10);
  const double Re_c = 5600 + 200 * g56 / (g56 - g58);
  EXPECT_NEAR(Re_c, 5773.27, 0.01);
  EXPECT_NEAR(Re_c, 5772.22, 2.0);
}

// Issue 12: eigenfunctions of any field by name; the column is headed by the field it holds
// (plane Poiseuille's default is its first field, u; before, it was headed "nu"). The panel at
// Orszag's critical point (alpha 1.02056, Re 5772.22) is neutral (growth within 1e-5 of 0:
// Re_c = 5772.2218 at N = 64) with c = 0.264.
TEST(Scenes, EigenfunctionOfAFieldByName) {
  const fs::path yaml = fs::temp_directory_path() / "neutral_scene_eigenfunction_os.yaml";
  std::ofstream(yaml) << "scene: eigenfunction\nproblem: plane_poiseuille\npanels:\n  - {alpha: 1.02056, Re: 5772.22}\n"
                         "eigenfunction: {n_X: 11, n_Y: 11}\ndiscretization: {method: chebyshev, N: 64}\noutput: {plot: false}\n";
  for (const std::string field : {"", "v"}) {
    const fs::path out = fs::temp_directory_path() / ("neutral_scene_eigenfunction_os_" + field);
    fs::remove_all(out);
    const std::string cmd = std::string(NEUTRAL_BINARY) + " " + yaml.string() + " --out " + out.string() +
                            (field.empty() ? "" : " --set eigenfunction.field=" + field) + " > " + out.string() + ".log 2>&1";
    ASSERT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 0) << cmd;
    EXPECT_EQ(first_line(out / "eigenfunction.csv"), "X,Y," + (field.empty() ? std::string("u") : field));
    const nlohmann::json j = read_json(out / "modes.json");
    EXPECT_LT(std::abs(j["panels"][0]["growth"].get<double>()), 1e-5);
    EXPECT_NEAR(j["panels"][0]["c"].get<double>(), 0.264, 0.0005);  // plane Poiseuille's name of the speed
    // max |f| = 1 over the nodes: the table, interpolated between them, stays near it (the
    // polynomial may rise above the largest node by its curvature over a node spacing).
    double largest = 0;
    for (const auto& r : read_csv(out / "eigenfunction.csv")) largest = std::max(largest, std::abs(cell(r, field.empty() ? "u" : field)));
    EXPECT_LE(largest, 1 + 1e-3);
    EXPECT_GT(largest, 0.5);
  }
}

// Issue 12: a scene kind that does not apply to the problem is bad input (exit 2) saying why:
// a neutral curve of plane Poiseuille flow (one parameter) and a sensitivity scene of
// Rayleigh-Benard convection (two parameters, none left to vary).
TEST(Scenes, KindsThatDoNotApplyExitTwoSayingWhy) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"scene: neutral_curve\nproblem: plane_poiseuille\nneutral: {from: 1, to: 2}\n",
       "scene kind neutral_curve does not apply to problem plane_poiseuille: a boundary traced in one parameter while "
       "solving for another needs 2 parameters and the problem has 1 (Re); scene wavenumber_curve traces the neutral "
       "curve in (alpha, a parameter)"},
      {"scene: sensitivity\nproblem: rayleigh_benard\n",
       "scene kind sensitivity does not apply to problem rayleigh_benard: a boundary in two parameters moved by a third "
       "needs 3 parameters and the problem has 2 (Ra, Pr)"}};
  for (size_t i = 0; i < cases.size(); ++i) {
    const fs::path yaml = fs::temp_directory_path() / ("neutral_scene_not_applicable_" + std::to_string(i) + ".yaml");
    std::ofstream(yaml) << cases[i].first;
    const std::string log = yaml.string() + ".log";
    const std::string cmd = std::string(NEUTRAL_BINARY) + " " + yaml.string() + " --check > " + log + " 2>&1";
    EXPECT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 2) << cmd;
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find(cases[i].second), std::string::npos) << text;
  }
}

namespace {

// A stopped trace's files agree with each other (issue 9, item 8): summary.json's status and
// reason, as many rows as it says, its last_row the CSV's last row, the full header, no NaN,
// no temporary file, no picture. Returns the rows.
std::vector<std::map<std::string, std::string>> expect_consistent_partial(const fs::path& out, const std::string& status,
                                                                          const std::string& reason) {
  const auto s = read_json(out / "summary.json");
  EXPECT_EQ(s["status"], status);
  EXPECT_NE(s.value("reason", "").find(reason), std::string::npos) << s.dump();
  const auto rows = read_csv(out / "neutral_curve.csv");
  EXPECT_FALSE(rows.empty());
  if (rows.empty()) return rows;
  EXPECT_EQ(s["cases"].back()["status"], status);
  EXPECT_EQ(s["cases"].back()["points"].get<size_t>(), rows.size());
  expect_digits(cell(rows.back(), "nubar"), s["last_row"]["nubar"].get<double>(), "last row's nubar");
  expect_digits(cell(rows.back(), "width"), s["last_row"]["width"].get<double>(), "last row's width");
  EXPECT_EQ(first_line(out / "neutral_curve.csv"),
            "nubar,width,d_over_delta,K,frequency,speed,symmetry,branch,onset,error,K_error,"
            "dwidth_de_p,dwidth_dphi,dwidth_dalpha,dwidth_dnu_m,dwidth_de_w,dwidth_dnubar");
  for (size_t i = 1; i < rows.size(); ++i) EXPECT_GT(cell(rows[i], "nubar"), cell(rows[i - 1], "nubar")) << "row " << i;
  for (const std::string f : {"neutral_curve.csv", "switches.csv", "summary.json"}) {
    std::ifstream in(out / f);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text.find("nan"), std::string::npos) << f;
  }
  EXPECT_TRUE(nc::testing::leftovers(out).empty());
  EXPECT_FALSE(fs::exists(out / "neutral_curve.png"));
  return rows;
}

// A row of a partial file is a neutral point on the run's grid: a finite-K row by
// solve_critical_point alone, from its width 1% off and its K; a long-wave row by the error
// estimator's own Newton on a2 = 0 (NeutralPointChecker on the grid itself) from 1% off. Both
// find its width to 1e-8.
void expect_neutral_row(const std::map<std::string, std::string>& row, const std::vector<std::string>& sets) {
  const SceneInput in = read_scene(std::string(NEUTRAL_SOURCE_DIR) + "/yaml/figure6.yaml", sets);
  std::vector<double> p = in.cases[0].p;
  const int nubar = in.problem->param_index("nubar"), width = in.problem->param_index("width");
  p[nubar] = cell(row, "nubar");
  p[width] = 1.01 * cell(row, "width");
  if (row.at("onset") == "long-wave") {
    NeutralPointChecker on_grid(*in.problem, in.grid.make(), p, width, true);
    const CheckedPoint c = on_grid.long_wave(0, p, cell(row, "speed"));
    ASSERT_TRUE(c.converged) << c.message;
    EXPECT_NEAR(c.mu, cell(row, "width"), 1e-8 * c.mu);
    return;
  }
  const Symmetry s = row.at("symmetry") == "A" ? Symmetry::Antisymmetric : Symmetry::Symmetric;
  const NeutralPoint np = solve_critical_point(*in.problem, in.grid.make(), p, width, cell(row, "K"), &s);
  ASSERT_TRUE(np.converged) << np.message;
  EXPECT_NEAR(np.mu, cell(row, "width"), 1e-8 * np.mu);
}

}  // namespace

// A trace that fails midway keeps what it traced (issue 9, item 8): figure 6 from nubar 0.6
// towards 0.66, past nu_m = 0.65 where the granular closures end (N = 32). Exit 1 naming the
// rule broken; the 17 rows up to nubar 0.6499999 (long-wave) in neutral_curve.csv, summary.json
// saying failed, where and why; its rows true neutral points (checked: the first, 0.6, and the
// fifth, 0.634). Their estimates are made, to the last row: the long-wave gradient is exact
// (second-order AD along the base tangent), so nothing steps past nu_m. Before, its central
// differences in nubar (step 2e-3) crossed nu_m = 0.65 from the row at 0.6485 ("L0 is zero",
// NaN closures) and every estimate was lost. The estimates grow towards nu_m, where the
// closures are singular (1e-11 at 0.6485, 3e-7 at 0.6499999).
TEST(Scenes, NeutralCurveFailureKeepsTheTracedPart) {
  const fs::path out = fs::temp_directory_path() / "neutral_scene_failure_keeps";
  fs::remove_all(out);
  const std::vector<std::string> sets = {"neutral.from=0.6", "neutral.to=0.66", "discretization.N=32", "neutral.n_K=12",
                                         "neutral.mu_min=5", "neutral.mu_max=30"};
  std::vector<std::string> args = {std::string(NEUTRAL_SOURCE_DIR) + "/yaml/figure6.yaml", "--out", out.string()};
  for (const auto& s : sets) args.push_back("--set"), args.push_back(s);
  const nc::testing::ToolRun r = nc::testing::run_tool(args);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("nubar < nu_m"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the partial results are in " + out.string()), std::string::npos) << r.err;
  const auto rows = expect_consistent_partial(out, "failed", "nubar < nu_m");
  ASSERT_GE(rows.size(), 2u);
  EXPECT_GE(cell(rows.front(), "nubar"), 0.6);
  EXPECT_LT(cell(rows.back(), "nubar"), 0.65);
  const auto s = read_json(out / "summary.json");
  EXPECT_TRUE(s["cases"][0]["estimated"].get<bool>()) << s.dump();
  EXPECT_FALSE(s["cases"][0].contains("estimates_failed")) << s.dump();
  for (const auto& row : rows) {
    EXPECT_GT(cell(row, "error"), 0) << row.at("nubar");
    EXPECT_LT(cell(row, "error"), 1e-5) << row.at("nubar");
    EXPECT_TRUE(std::isfinite(cell(row, "dwidth_dnubar"))) << row.at("nubar");
  }
  expect_neutral_row(rows.front(), sets);
  expect_neutral_row(rows.at(4), sets);
}

// SIGTERM during a trace (issue 9, item 8): the tool exits 128 + 15 and leaves the rows it had
// accepted, summary.json saying stopped by SIGTERM and where. Figure 6 at N = 32 over the whole
// range; the signal once a published summary.json shows three rows (an audit may cut some of
// them before the signal: then fewer, and the run says so).
TEST(Scenes, NeutralCurveSignalKeepsTheTracedPart) {
  const fs::path out = fs::temp_directory_path() / "neutral_scene_signal_keeps";
  fs::remove_all(out);
  const std::vector<std::string> sets = {"discretization.N=32", "neutral.n_K=20"};
  std::vector<std::string> args = {std::string(NEUTRAL_SOURCE_DIR) + "/yaml/figure6.yaml", "--out", out.string()};
  for (const auto& s : sets) args.push_back("--set"), args.push_back(s);
  nc::testing::ToolRun r = nc::testing::start_tool(args);
  size_t seen = 0;
  for (int i = 0; i < 6000 && seen < 3; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::ifstream in(out / "summary.json");
    if (!in) continue;
    const auto s = nlohmann::json::parse(in, nullptr, false);  // published by rename: whole or absent
    ASSERT_FALSE(s.is_discarded());
    EXPECT_EQ(s["status"], "running");
    seen = s["cases"].back()["points"].get<size_t>();
  }
  ASSERT_GE(seen, 3u);
  ::kill(r.pid, SIGTERM);
  nc::testing::finish_tool(r, 60);
  EXPECT_EQ(r.code, 128 + SIGTERM) << r.err;
  EXPECT_NE(r.err.find("stopped by SIGTERM; the partial results are in " + out.string()), std::string::npos) << r.err;
  const auto rows = expect_consistent_partial(out, "stopped", "stopped by SIGTERM");
  ASSERT_FALSE(rows.empty());
  // Fewer rows than were published only if an audit cut them since (it says so).
  if (rows.size() < seen) EXPECT_NE(r.out.find("tracing again from"), std::string::npos) << r.out;
  EXPECT_FALSE(read_json(out / "summary.json")["cases"][0]["estimated"].get<bool>());
  EXPECT_EQ(rows.back().count("error"), 1u);
  EXPECT_EQ(rows.back().at("error"), "");  // no estimate yet: empty, never NaN
  expect_neutral_row(rows.back(), sets);
}

// neutral.at (issue 9, item 6) and plot.sensitivity (issue 13, item 2) on figure 6 reduced
// (run_scene: nubar 0.05-0.09, N = 32). Each value of neutral.at is a row of its own, and an
// independent solve_critical_point there from 1% off agrees to 1e-8; summary.json lists them.
// sensitivity_band.csv holds width -+ 0.01 dwidth/de_p of every row of neutral_curve.csv (to
// the 10 digits both are printed with) and d/Delta at both, and the picture draws it.
TEST(Scenes, NeutralCurveAtRowsAndSensitivityBand) {
  const fs::path out = run_scene("figure6", "--set 'neutral.at=[0.0625, 0.0811]' --set plot.sensitivity.parameter=e_p "
                                            "--set plot.sensitivity.delta=0.01");
  const auto rows = read_csv(out / "neutral_curve.csv");
  const auto s = read_json(out / "summary.json");
  ASSERT_EQ(s["cases"][0]["at"].size(), 2u);
  const std::vector<std::string> sets = {"neutral.to=0.09", "discretization.N=32", "neutral.n_K=20"};
  for (size_t k = 0; k < 2; ++k) {
    const auto& a = s["cases"][0]["at"][k];
    const double v = k == 0 ? 0.0625 : 0.0811;
    EXPECT_EQ(a["nubar"].get<double>(), v);
    const auto& row = rows.at(a["row"].get<size_t>());
    EXPECT_EQ(cell(row, "nubar"), v);
    EXPECT_NEAR(a["width"].get<double>(), cell(row, "width"), 1e-9 * cell(row, "width"));
    expect_neutral_row(row, sets);
  }
  const auto band = read_csv(out / "sensitivity_band.csv");
  EXPECT_EQ(first_line(out / "sensitivity_band.csv"),
            "nubar,width,width_minus,width_plus,d_over_delta_minus,d_over_delta_plus");
  ASSERT_EQ(band.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    const double w = cell(rows[i], "width"), shift = 0.01 * cell(rows[i], "dwidth_de_p");
    EXPECT_EQ(cell(band[i], "nubar"), cell(rows[i], "nubar"));
    EXPECT_NEAR(cell(band[i], "width_minus"), w - shift, 2e-9 * w) << "row " << i;
    EXPECT_NEAR(cell(band[i], "width_plus"), w + shift, 2e-9 * w) << "row " << i;
    EXPECT_NEAR(cell(band[i], "d_over_delta_minus"), 1 / (w - shift), 2e-9 / w) << "row " << i;
    EXPECT_NEAR(cell(band[i], "d_over_delta_plus"), 1 / (w + shift), 2e-9 / w) << "row " << i;
  }
  EXPECT_EQ(s["sensitivity_band"]["parameter"], "e_p");
  EXPECT_NE(nc::testing::read_text((out / "neutral_curve.gp").string()).find("'sensitivity_band.csv'"), std::string::npos);
}

// discretization.tolerance in the neutral_curve scene (issue 10, item 2): the whole curve
// traced again at N raised by 1.5 until its rows' and switches' largest estimate meets it.
// figure 6 reduced (run_scene: nubar 0.05-0.09, N = 32): N = 32's rows carry up to 6.7e-7
// (measured: nubar 0.05, where N = 48 moves the width by 3.3e-7), so 1e-7 takes N = 48 (its
// largest 9.6e-10). The width at nubar 0.09 is then the critical point of an
// independent solve at Chebyshev N = 96 to within the tolerance.
TEST(Scenes, NeutralCurveToleranceChoosesN) {
  const fs::path out = run_scene("figure6", "--set discretization.tolerance=1e-7 --set output.plot=false");
  const nlohmann::json j = read_json(out / "summary.json");
  EXPECT_EQ(j["cases"][0]["N"].get<int>(), 48);
  EXPECT_EQ(j["cases"][0]["tolerance"].get<double>(), 1e-7);
  EXPECT_LE(j["error"].get<double>(), 1e-7);
  const auto rows = read_csv(out / "neutral_curve.csv");
  ASSERT_FALSE(rows.empty());
  const auto& last = rows.back();
  granular::GranularChannel problem;
  const Symmetry s = Symmetry::Symmetric;
  const NeutralPoint fine = solve_critical_point(problem, make_chebyshev_grid(96),
                                                 nc::testing::granular_params(0.09, cell(last, "width"), 0.5),
                                                 granular::kWidth, cell(last, "K"), &s);
  ASSERT_TRUE(fine.converged) << fine.message;
  EXPECT_NEAR(cell(last, "width"), fine.mu, 1e-7 * fine.mu);
}
