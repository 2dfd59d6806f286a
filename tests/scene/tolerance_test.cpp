// discretization.tolerance (issue 10, item 2): a tolerance that no grid can meet is refused,
// exit 1, naming the N and the error reached, with nothing written; the wavenumber_curve scene
// raises N as the others do. Every estimate is at least its grid's round-off floor, 1e-15 N^2
// (grid.hpp), so 1e-20 is out of reach at every N: the scene stops after its own N, whose
// estimate it names, instead of tracing again up to the cap.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <nlohmann/json.hpp>

#include "scene/result_files.hpp"

namespace fs = std::filesystem;

namespace {

struct ToolResult {
  int status = -1;
  std::string log;
  fs::path out;
};

ToolResult run(const std::string& stem, const std::string& args) {
  ToolResult r;
  // The test's name in the directory: ctest runs this file's tests at once, and both run
  // rayleigh_benard_curve (one's remove_all emptied the other's output; CI, session 6).
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  r.out = fs::temp_directory_path() / ("neutral_tolerance_" + test + "_" + stem);
  fs::remove_all(r.out);
  const std::string log = r.out.string() + ".log";
  const std::string cmd = std::string(NEUTRAL_BINARY) + " " + NEUTRAL_SOURCE_DIR + "/yaml/" + stem + ".yaml --out " +
                          r.out.string() + " --set output.plot=false " + args + " > " + log + " 2>&1";
  r.status = WEXITSTATUS(std::system(cmd.c_str()));
  std::ifstream in(log);
  r.log.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return r;
}

// Exit 1, the message naming the tolerance, the error reached (a number above it, below 1) at
// the scene's own N, and why no finer N was tried; no result file.
void expect_refused(const std::string& stem, const std::string& args, int N) {
  SCOPED_TRACE(stem);
  const ToolResult r = run(stem, args + " --set discretization.tolerance=1e-20");
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("discretization.tolerance = 1e-20 not met"), std::string::npos) << r.log;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.log, m, std::regex(R"(\) is ([0-9.e+-]+) at discretization\.N = ([0-9]+))"))) << r.log;
  const double reached = std::stod(m[1].str());
  EXPECT_TRUE(reached > 1e-20 && reached < 1) << r.log;
  EXPECT_EQ(std::stoi(m[2].str()), N) << r.log;
  EXPECT_NE(r.log.find("round-off floor"), std::string::npos) << r.log;
  EXPECT_TRUE(!fs::exists(r.out) || fs::is_empty(r.out)) << r.out;
}

}  // namespace

TEST(Tolerance, UnreachableIsRefusedByEveryScene) {
  expect_refused("figure2", "--set discretization.N=32", 32);
  expect_refused("figure5",
                 "--set state.width=33.3 --set sweep.from=0.1 --set sweep.to=0.2 --set sweep.max_step=0.05 "
                 "--set discretization.N=16",
                 16);
  expect_refused("figure7", "--set wall.e_w=0.5 --set dispersion.n_K=8 --set discretization.N=24", 24);
  expect_refused("orr_sommerfeld", "--set discretization.N=48", 48);
  expect_refused("figure6", "--set neutral.to=0.07 --set discretization.N=32 --set neutral.n_K=16", 32);
  expect_refused("sensitivity",
                 "--set neutral.from=0.08 --set neutral.to=0.1 --set neutral.mu_min=15 --set neutral.mu_max=40 "
                 "--set discretization.N=32 --set neutral.n_K=16 --set 'sensitivity.e_p=[0.95]' "
                 "--set 'sensitivity.e_w=[0.5]' --set sensitivity.steps=0",
                 32);
  expect_refused("rayleigh_benard_curve", "--set curve.K_min=2 --set curve.K_max=4.5 --set discretization.N=12", 12);
}

// The wavenumber_curve scene raises N until its rows and its critical point meet the
// tolerance: Rayleigh-Benard (rigid plates) from N = 10, whose largest estimate is 2.3e-7 (a
// row's), to N = 16 (measured: 3.4e-11, the critical point's); the critical Ra then within its
// own estimate of the scene file's N = 32 value 1707.76178 (Reid & Harris: 1707.762). Until
// session 7 the largest estimate of this curve did not fall with N (a zero frequency's
// round-off read as a relative error, and the rows' own polish error; docs/accuracy.md): N = 10
// carried 1.1e-5 and N = 16 5.7e-7, so this test asked for 1e-5; N = 10 now meets that itself.
TEST(Tolerance, WavenumberCurveRaisesN) {
  const ToolResult r = run("rayleigh_benard_curve",
                           "--set curve.K_min=2 --set curve.K_max=4.5 --set discretization.N=10 --set discretization.tolerance=1e-7");
  ASSERT_EQ(r.status, 0) << r.log;
  const auto s = nc::result_files::read_json(r.out / "summary.json");
  EXPECT_EQ(s["N"].get<int>(), 16);
  EXPECT_LE(s["error"].get<double>(), 1e-7);
  EXPECT_EQ(s["tolerance"].get<double>(), 1e-7);
  const auto c = nc::result_files::read_json(r.out / "critical.json");
  EXPECT_NEAR(c["Ra"].get<double>(), 1707.76178, 1707.76178 * c["error"].get<double>() + 5e-6);
  EXPECT_NE(r.log.find("discretization.tolerance = 1e-07: N = 10 reaches"), std::string::npos) << r.log;
}
