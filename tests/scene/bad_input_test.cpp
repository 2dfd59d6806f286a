// Bad input: one clear error naming file, line and column and the rule broken; exit status 2;
// nothing written.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "neutral/scene/scene.hpp"

namespace fs = std::filesystem;
using namespace nc;

namespace {

std::string write_scene(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "neutral_bad_input";
  fs::create_directories(dir);
  const fs::path p = dir / (name + ".yaml");
  std::ofstream(p) << text;
  return p.string();
}

const char* kGood =
    "scene: base_state\n"
    "material: {e_p: 0.95, phi: 0.6}\n"
    "wall:\n"
    "  e_w: 0.5\n"
    "state: {nubar: 0.15, width: 33.3}\n"
    "discretization: {N: 24}\n";

// Replaces `from` in the good scene by `to` and expects read_scene to fail with a message
// containing each of `expected`.
void expect_error(const std::string& name, const std::string& from, const std::string& to,
                  const std::vector<std::string>& expected) {
  std::string text = kGood;
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  const std::string path = write_scene(name, text);
  try {
    read_scene(path, {});
    FAIL() << name << ": no error";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    for (const auto& s : expected) EXPECT_NE(msg.find(s), std::string::npos) << name << ": '" << s << "' not in: " << msg;
  }
}

}  // namespace

TEST(BadInput, GoodSceneReads) {
  const SceneInput in = read_scene(write_scene("good", kGood), {});
  EXPECT_EQ(in.cases.size(), 1u);
}

TEST(BadInput, UnknownKey) {
  expect_error("unknown", "phi: 0.6}", "phi: 0.6, colour: red}", {"unknown.yaml:2:", "unknown key 'material.colour'"});
}
TEST(BadInput, MissingValue) { expect_error("missing", "e_w: 0.5", "e_w:", {"missing.yaml:4:", "'wall.e_w' has no value", "0 <= e_w <= 1"}); }
TEST(BadInput, MistypedValue) { expect_error("mistyped", "nubar: 0.15", "nubar: lots", {"mistyped.yaml:5:", "'state.nubar' = lots is not a number"}); }
TEST(BadInput, RestitutionOutOfRange) {
  expect_error("ep", "e_p: 0.95", "e_p: 1.2", {"ep.yaml:2:", "0 <= e_p <= 1"});
  expect_error("ew", "e_w: 0.5", "e_w: -0.1", {"ew.yaml:4:", "0 <= e_w <= 1"});
}
TEST(BadInput, NegativeSpecularity) { expect_error("phi", "phi: 0.6", "phi: -0.2", {"phi.yaml:2:", "0 < phi <= 1"}); }
TEST(BadInput, NubarOutsideZeroToNuM) {
  expect_error("nubar0", "nubar: 0.15", "nubar: 0", {"nubar0.yaml:5:", "0 < nubar"});
  expect_error("nubar1", "nubar: 0.15", "nubar: 0.66", {"nubar1.yaml:5:", "nubar < nu_m"});
}
TEST(BadInput, NonPositiveWidth) { expect_error("width", "width: 33.3", "width: 0", {"width.yaml:5:", "width > 0"}); }
TEST(BadInput, TooFewNodes) {
  expect_error("n", "N: 24", "N: 4", {"n.yaml:6:", "8 <= N <= 2000"});
  expect_error("nodd", "N: 24", "N: 25", {"nodd.yaml:6:", "must be even"});
}
TEST(BadInput, MalformedYaml) { expect_error("malformed", "wall:\n  e_w: 0.5", "wall: [e_w: 0.5", {"malformed.yaml:", "malformed YAML"}); }
TEST(BadInput, ListWhereOneValueBelongs) { expect_error("list", "N: 24", "N: [24, 32]", {"list.yaml:6:", "takes one value"}); }
TEST(BadInput, SetOverrideIsCheckedToo) {
  try {
    // A file of its own: ctest runs GoodSceneReads in another process at the same time, and a
    // file one test truncates to rewrite read empty in the other (seen: "a scene file is a YAML
    // mapping", once in session 12's seven runs of the suite).
    read_scene(write_scene("good_with_override", kGood), {"wall.e_w=1.5"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--set wall.e_w=1.5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("0 <= e_w <= 1"), std::string::npos) << e.what();
  }
}

// End to end: the executable exits 2, prints one error line, and creates no output.
TEST(BadInput, ExecutableExitsTwoAndWritesNothing) {
  std::string text = kGood;
  text.replace(text.find("e_p: 0.95"), 9, "e_p: 7");
  const std::string path = write_scene("exit2", text);
  const fs::path out = fs::temp_directory_path() / "neutral_bad_input_out";
  fs::remove_all(out);
  const fs::path err = fs::temp_directory_path() / "neutral_bad_input.err";
  const std::string cmd = std::string(NEUTRAL_BINARY) + " " + path + " --out " + out.string() + " 2> " + err.string();
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_FALSE(fs::exists(out));
  std::ifstream in(err);
  std::string line, all;
  int lines = 0;
  while (std::getline(in, line)) all += line, ++lines;
  EXPECT_EQ(lines, 1) << all;
  EXPECT_NE(all.find("exit2.yaml:2:"), std::string::npos) << all;
}

// wavenumber_curve: a parameter the problem lacks, and a starting K outside [K_min, K_max].
TEST(BadInput, WavenumberCurveKeys) {
  const std::string head = "scene: wavenumber_curve\nproblem: plane_poiseuille\nstate: {Re: 5800}\n";
  auto fails = [&](const std::string& name, const std::string& curve, const std::vector<std::string>& expected) {
    try {
      read_scene(write_scene(name, head + curve), {});
      FAIL() << name << ": no error";
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      for (const auto& s : expected) EXPECT_NE(msg.find(s), std::string::npos) << name << ": '" << s << "' not in: " << msg;
    }
  };
  fails("wc_mu", "curve: {solve_for: width, K: 1.02}\n", {"wc_mu.yaml:4:", "not a parameter of problem plane_poiseuille"});
  fails("wc_K", "curve: {solve_for: Re, K: 1.02, K_max: 1.0}\n", {"wc_K.yaml:4:", "'curve.K_max' must be above curve.K"});
  fails("wc_neg", "curve: {solve_for: Re, K: -1}\n", {"wc_neg.yaml:4:", "K > 0"});
}

// neutral.at (issue 9, item 6): a value outside [from, to] is refused at the value itself, in
// the file (line 4, column 42: the second element) or at its --set argument.
TEST(BadInput, NeutralAtOutsideTheTracedRange) {
  const std::string scene =
      "scene: neutral_curve\n"
      "wall: {e_w: 0.5}\n"
      "discretization: {N: 32}\n"
      "neutral: {from: 0.05, to: 0.6, at: [0.3, 0.65]}\n";
  const std::string path = write_scene("at_range", scene);
  try {
    read_scene(path, {});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("at_range.yaml:4:42: error: 'neutral.at' = 0.65 is outside the traced range"), std::string::npos) << msg;
    EXPECT_NE(msg.find("neutral.from = 0.05 and neutral.to = 0.6"), std::string::npos) << msg;
  }
  try {
    read_scene(path, {"neutral.at=0.01"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("--set neutral.at=0.01: error: 'neutral.at' = 0.01 is outside", 0), 0u) << msg;
  }
  EXPECT_EQ(read_scene(path, {"neutral.at=[0.05, 0.6]"}).kind, "neutral_curve");  // the ends are inside
}

// plot.sensitivity.parameter (issue 13, item 2) names a material or wall parameter of the
// problem: anything else is refused with the list of those, from the problem.
TEST(BadInput, SensitivityBandParameterIsAMaterialOrWallParameter) {
  const std::string path = write_scene("band_parameter",
                                       "scene: neutral_curve\nwall: {e_w: 0.5}\nneutral: {from: 0.05, to: 0.6}\n"
                                       "plot:\n  sensitivity: {parameter: nubar, delta: 0.01}\n");
  try {
    read_scene(path, {});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("band_parameter.yaml:5:28: error: 'plot.sensitivity.parameter' = nubar is not a material or wall "
                       "parameter of problem granular_channel (one of e_p, phi, alpha, nu_m, e_w)"),
              std::string::npos)
        << msg;
  }
  try {
    read_scene(path, {"plot.sensitivity={delta: 0.02}"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'plot.sensitivity.delta' needs 'plot.sensitivity.parameter'"), std::string::npos) << e.what();
  }
}

// fd above N = 400 is the sparse path (grid.hpp): base_state, dispersion and eigenfunction take
// it to 2000; a kind that still solves dense systems refuses it at discretization.N (line 6 of
// the file below), saying why, before anything is computed.
TEST(BadInput, DenseOnlyKindsRefuseSparseFdGrids) {
  const std::string head = "scene: critical_point\nproblem: granular_channel\nwall: {e_w: 0.5}\n"
                           "state: {nubar: 0.15, width: 28.7}\ncritical: {solve_for: width, K: 0.62, symmetry: S}\n";
  const std::string fd = "discretization: {method: fd, fd_order: 4, N: 1000}\n";
  try {
    read_scene(write_scene("sparse_critical", head + fd), {});
    FAIL() << "critical_point at fd N = 1000: no error";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    for (const std::string s : {"sparse_critical.yaml:6:", "critical_point takes fd N up to 400", "bordered Newton"})
      EXPECT_NE(msg.find(s), std::string::npos) << "'" << s << "' not in: " << msg;
  }
  // At the limit it reads; a kind of the sparse path reads at 2000.
  EXPECT_NO_THROW(read_scene(write_scene("dense_critical", head + "discretization: {method: fd, fd_order: 4, N: 400}\n"), {}));
  std::string base = kGood;
  base.replace(base.find("{N: 24}"), 7, "{method: fd, N: 2000}");
  EXPECT_NO_THROW(read_scene(write_scene("sparse_base", base), {}));
}
