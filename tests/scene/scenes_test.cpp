// Every scene in yaml/ runs (at reduced N), exits 0 and writes the files its kind promises,
// with the promised CSV headers; numbers in them agree with a direct library solve.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "base_fixture.hpp"
#include "neutral/scene/scene.hpp"

namespace fs = std::filesystem;
using namespace nc;

namespace {

std::string first_line(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  return line;
}

// Runs a scene through the executable; returns the output directory.
fs::path run_scene(const std::string& stem, const std::string& extra = "") {
  const fs::path out = fs::temp_directory_path() / ("neutral_scene_" + stem);
  fs::remove_all(out);
  const std::string cmd = std::string(NEUTRAL_BINARY) + " " + NEUTRAL_SOURCE_DIR + "/yaml/" + stem +
                          ".yaml --out " + out.string() + " --set discretization.N=32 " + extra + " > " +
                          (out.string() + ".log") + " 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 0) << cmd;
  return out;
}

const std::map<std::string, std::vector<std::string>> kFiles = {
    {"base_state", {"profile.csv", "summary.json", "profile.png"}},
    {"base_sweep", {"sweep.csv", "summary.json", "sweep.png"}},
};

}  // namespace

TEST(Scenes, EveryYamlRunsAndWritesItsFiles) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(NEUTRAL_SOURCE_DIR) / "yaml")) {
    if (entry.path().extension() != ".yaml") continue;
    const SceneInput in = read_scene(entry.path().string(), {"discretization.N=32"});
    const std::string stem = entry.path().stem().string();
    const fs::path out = run_scene(stem);
    ASSERT_TRUE(kFiles.count(in.kind)) << "no expectation for scene kind " << in.kind;
    for (const auto& f : kFiles.at(in.kind)) EXPECT_TRUE(fs::exists(out / f)) << stem << ": " << f;
    ++n;
  }
  EXPECT_GE(n, 4);
}

// figure2.yaml: profile.csv has a leading e_w column (two wall conditions), then Y,u,nu,T; the
// summary's A equals a direct solve at the same N.
TEST(Scenes, BaseStateOutputsMatchTheLibrary) {
  const fs::path out = run_scene("figure2");
  EXPECT_EQ(first_line(out / "profile.csv"), "e_w,Y,u,nu,T");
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
  EXPECT_EQ(first_line(one / "profile.csv"), "Y,u,nu,T");
  std::ifstream(one / "summary.json") >> j;
  EXPECT_EQ(j["cases"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["e_w"].get<double>(), 0.97);
}

TEST(Scenes, SweepHeader) {
  const fs::path out = run_scene("figure5");
  EXPECT_EQ(first_line(out / "sweep.csv"), "width,nubar,A,ubar,flux");
}
