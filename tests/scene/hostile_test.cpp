// Hostile but fair input and faults (issue 11): each defect found against d948eb5 as a test.
// Every bad input must end with exit status 2 and one line naming the file:line:col or the
// --set argument or --out; a failed run (exit 1) or a signal leaves the output directory as
// it was (a neutral curve with rows keeps them: scenes_test); a run's files replace the
// previous run's as a set; no shell ever runs.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>

#include "neutral/scene/scene.hpp"
#include "scene/run_tool.hpp"

namespace fs = std::filesystem;
using namespace nc;
using nc::testing::count_lines;
using nc::testing::leftovers;
using nc::testing::run_tool;
using nc::testing::start_tool;
using nc::testing::finish_tool;
using nc::testing::ToolRun;

namespace {

const std::string kSource = NEUTRAL_SOURCE_DIR;
const std::string kFigure2 = kSource + "/yaml/figure2.yaml";

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("neutral_hostile_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string write_file(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

std::set<std::string> names_in(const fs::path& d) {
  std::set<std::string> s;
  for (const auto& e : fs::directory_iterator(d)) s.insert(e.path().filename().string());
  return s;
}

std::string first_line(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  return line;
}

// Expects exit status 2 with exactly one line on stderr starting with `prefix` and holding
// every one of `parts`, nothing on stdout, within a second.
void expect_refused(const ToolRun& r, const std::string& prefix, const std::vector<std::string>& parts) {
  EXPECT_TRUE(r.exited) << "ended by signal " << r.sig;
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << "'" << prefix << "' does not start: " << r.err;
  for (const auto& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << "'" << p << "' not in: " << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_LT(r.seconds, 1.0);
}

// A fake gnuplot on PATH: a shell script (the test's own, not the tool's).
fs::path fake_gnuplot(const std::string& name, const std::string& body) {
  const fs::path bin = fresh_dir("bin_" + name);
  write_file(bin / "gnuplot", "#!/bin/sh\n" + body);
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  return bin;
}

std::string path_with(const fs::path& bin) { return "PATH=" + bin.string() + ":" + std::string(getenv("PATH")); }

}  // namespace

// 1. The output path reaches gnuplot as a working directory, never through a shell: a path
// that would run `touch PWNED` under sh -c creates no such file, and the picture is drawn.
TEST(Hostile, OutPathIsNeverGivenToAShell) {
  const fs::path cwd = fresh_dir("shell");
  const std::string out = "x'; touch PWNED; echo '";
  const ToolRun r = run_tool({kFigure2, "--out", out, "--set", "discretization.N=16"}, cwd.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(cwd / "PWNED"));
  EXPECT_FALSE(fs::exists(cwd / out / "PWNED"));
  EXPECT_TRUE(fs::exists(cwd / out / "profile.png"));
  EXPECT_TRUE(fs::exists(cwd / out / "profile.csv"));
  EXPECT_TRUE(leftovers(cwd).empty());
}

// 2. What validates is what runs: integers are decimal, so octal-looking and float-looking
// values are refused instead of read as 52, 8 or 48.
TEST(Hostile, IntegersAreDecimalOnly) {
  for (const std::string v : {"064", "08", "48.0", "1e2", "0x30", "4 8"}) {
    const std::string arg = "discretization.N=" + v;
    expect_refused(run_tool({kFigure2, "--check", "--set", arg}), "--set " + arg + ": error:", {"is not an integer"});
  }
  const fs::path d = fresh_dir("octal");
  const std::string scene = write_file(d / "s.yaml", "scene: dispersion\ndispersion: {n_K: 010}\n");
  expect_refused(run_tool({scene, "--check"}), scene + ":2:", {"'dispersion.n_K' = 010 is not an integer"});
  // A decimal integer is read as written.
  EXPECT_EQ(read_scene(kFigure2, {"discretization.N=64"}).grid.N, 64);
  EXPECT_EQ(read_scene(kFigure2, {"discretization.N=+64"}).grid.N, 64);
}

// 2. A flat dotted key would pass the schema by its path and be ignored by the reader: refused.
TEST(Hostile, FlatDottedKeyRefused) {
  const fs::path d = fresh_dir("dotted");
  const std::string scene = write_file(d / "s.yaml", "scene: base_state\nstate.nubar: 0.40\n");
  expect_refused(run_tool({scene, "--check"}), scene + ":2:1: error:", {"'state.nubar' contains a '.'"});
}

// 2. Duplicate keys (yaml-cpp keeps the first silently) are refused at the second one.
TEST(Hostile, DuplicateKeysRefused) {
  const fs::path d = fresh_dir("dup");
  const std::string inner = write_file(d / "a.yaml", "scene: base_state\nstate: {nubar: 0.15, nubar: 0.40}\n");
  expect_refused(run_tool({inner, "--check"}), inner + ":2:22: error:", {"duplicate key 'nubar'", "line 2, column 9"});
  const std::string top = write_file(d / "b.yaml", "scene: base_state\nwall: {e_w: 0.5}\nwall: {e_w: 0.97}\n");
  expect_refused(run_tool({top, "--check"}), top + ":3:1: error:", {"duplicate key 'wall'"});
  // Inside a --set value too.
  expect_refused(run_tool({kFigure2, "--check", "--set", "state={nubar: 0.1, nubar: 0.2}"}),
                 "--set state={nubar: 0.1, nubar: 0.2}: error:", {"duplicate key 'nubar'"});
}

// 2. A second YAML document would be ignored: refused at its start.
TEST(Hostile, SecondDocumentRefused) {
  const fs::path d = fresh_dir("docs");
  const std::string scene = write_file(d / "s.yaml", "scene: base_state\n---\nstate: {nubar: 0.4}\n");
  expect_refused(run_tool({scene, "--check"}), scene + ":3:1: error:", {"second YAML document"});
}

// 3. Inputs that aborted (exit 134) end with exit 2: non-scalar keys at every level, a
// directory given as the scene.
TEST(Hostile, NoAbortOnNonScalarKeysOrADirectory) {
  const fs::path d = fresh_dir("abort");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"top", "scene: base_state\n? [a, b]\n: 1\n"},
      {"state", "scene: base_state\nstate:\n  ? [a, b]\n  : 1\n"},
      {"panels", "scene: eigenfunction\npanels:\n  - {K: 1, ? [a, b] : 1}\n"},
      {"null", "scene: base_state\nstate: {: 1}\n"}};
  for (const auto& [name, text] : cases) {
    const std::string scene = write_file(d / (name + ".yaml"), text);
    expect_refused(run_tool({scene, "--check"}), scene + ":", {"a key must be a plain name"});
  }
  expect_refused(run_tool({kSource + "/yaml", "--check"}), kSource + "/yaml: error:", {"is a directory"});
  expect_refused(run_tool({kSource + "/yaml"}), kSource + "/yaml: error:", {"is a directory"});
}

// 4. The work a scene asks for is counted before anything is built: every parameter of the
// granular problem listed with ten values (10^7 cases; the 10^8 ended in bad_alloc)
// and six lists (10^6) are refused at once with the count; the limit is a key.
TEST(Hostile, WorkBoundCountedBeforeAnyRun) {
  const fs::path d = fresh_dir("work");
  std::string ten = "[";
  for (int i = 1; i <= 10; ++i) ten += (i > 1 ? ", " : "") + std::to_string(0.05 * i);
  ten += "]";
  std::string widths = "[10, 20, 30, 40, 50, 60, 70, 80, 90, 100]";
  std::string seven = "scene: base_state\nmaterial: {e_p: " + ten + ", phi: " + ten + ", alpha: " + ten + ", nu_m: [0.6, 0.61, 0.62, 0.63, 0.64, 0.65, 0.66, 0.67, 0.68, 0.69]}\nwall: {e_w: " + ten + "}\nstate: {nubar: [0.1, 0.11, 0.12, 0.13, 0.14, 0.15, 0.16, 0.17, 0.18, 0.19], width: " + widths + "}\n";
  const std::string s7 = write_file(d / "seven.yaml", seven);
  expect_refused(run_tool({s7}), s7 + ":", {"asks for 10000000 cases", "limits.max_cases = 1000"});
  const std::string six = "scene: base_state\nmaterial: {e_p: " + ten + ", phi: " + ten + ", alpha: " + ten + "}\nwall: {e_w: " + ten + "}\nstate: {nubar: [0.1, 0.11, 0.12, 0.13, 0.14, 0.15, 0.16, 0.17, 0.18, 0.19], width: " + widths + "}\n";
  const std::string s6 = write_file(d / "six.yaml", six);
  expect_refused(run_tool({s6}), s6 + ":", {"asks for 1000000 cases"});
  // 10^4 cases: refused by default, accepted (checked, not run) with the limit raised.
  const std::string four = "scene: base_state\nmaterial: {e_p: " + ten + ", phi: " + ten + ", alpha: " + ten + "}\nwall: {e_w: " + ten + "}\n";
  const std::string s4 = write_file(d / "four.yaml", four);
  expect_refused(run_tool({s4, "--check"}), s4 + ":", {"asks for 10000 cases"});
  const ToolRun ok = run_tool({s4, "--check", "--set", "limits.max_cases=10000"});
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_NE(ok.out.find("10000 cases"), std::string::npos) << ok.out;
  // A contour map's grid counts too (10^8 points would not fit in memory).
  expect_refused(run_tool({kSource + "/yaml/contour_map.yaml", "--set", "map.n_x=10000", "--set", "map.n_y=10000"}),
                 kSource + "/yaml/contour_map.yaml", {"a grid of 100000000 points"});
}

// 6. An unusable --out is found before any computation (figure 7 took 8.5 s, then exit 1).
TEST(Hostile, UnusableOutRefusedBeforeComputing) {
  const std::string fig7 = kSource + "/yaml/figure7.yaml";
  expect_refused(run_tool({fig7, "--out", "/proc/foo"}), "--out /proc/foo: error:", {"cannot create"});
  const fs::path d = fresh_dir("outfile");
  const std::string file = write_file(d / "afile", "not a directory\n");
  expect_refused(run_tool({fig7, "--out", file}), "--out " + file + ": error:", {"not a directory"});
  expect_refused(run_tool({fig7, "--out", file + "/sub"}), "--out " + file + "/sub: error:", {});
  expect_refused(run_tool({fig7, "--check", "--out", file}), "--out " + file + ": error:", {"not a directory"});
  EXPECT_EQ(first_line(file), "not a directory");
}

// 7. A second run into a directory replaces the first run's files as a set: the old picture
// does not stay beside the new CSV; a file the tool did not write is left alone.
TEST(Hostile, ResultsReplaceTheEarlierRunAsASet) {
  const fs::path d = fresh_dir("stale");
  const fs::path out = d / "out";
  ToolRun r = run_tool({kFigure2, "--out", out.string(), "--set", "discretization.N=16"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(names_in(out), (std::set<std::string>{".neutral_curve.manifest", "profile.csv", "profile.gp", "profile.png", "summary.json"}));
  write_file(out / "notes.txt", "mine\n");
  r = run_tool({kFigure2, "--out", out.string(), "--set", "discretization.N=16", "--set", "wall.e_w=0.6", "--set", "output.plot=false"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(names_in(out), (std::set<std::string>{".neutral_curve.manifest", "notes.txt", "profile.csv", "summary.json"}));
  EXPECT_EQ(first_line(out / "profile.csv"), "Y,u,nu,T,u_error,nu_error,T_error");  // one wall now, no e_w column
  EXPECT_EQ(first_line(out / "notes.txt"), "mine");
}

// 5. Concurrent runs into one --out: each stages its files under mkdtemp names and commits
// under a lock, so all succeed and the directory holds one complete set, no temporary file.
TEST(Hostile, ConcurrentRunsIntoOneDirectory) {
  const fs::path out = fresh_dir("concurrent") / "out";
  for (int round = 0; round < 3; ++round) {
    std::vector<ToolRun> runs;
    for (int k = 0; k < 4; ++k) runs.push_back(start_tool({kFigure2, "--out", out.string(), "--set", "discretization.N=16"}));
    for (auto& r : runs) {
      finish_tool(r);
      EXPECT_EQ(r.code, 0) << r.err;
    }
    EXPECT_EQ(names_in(out), (std::set<std::string>{".neutral_curve.manifest", "profile.csv", "profile.gp", "profile.png", "summary.json"}));
    EXPECT_TRUE(leftovers(out).empty());
  }
}

// A failed solve (exit 1) changes nothing in --out, and says why in one line: no LOCA
// chatter, no leading blank line, a label for a single-case sweep.
TEST(Hostile, FailedRunLeavesTheDirectoryAsItWas) {
  const fs::path out = fresh_dir("failed") / "out";
  fs::create_directories(out);
  write_file(out / "sweep.csv", "earlier\n");
  const ToolRun r = run_tool({kSource + "/yaml/figure5.yaml", "--out", out.string(), "--set", "state.width=50", "--set",
                              "sweep.to=0.64", "--set", "discretization.N=16", "--set", "output.plot=false"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.find("Step size"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("failed: base_sweep: continuation"), std::string::npos) << r.err;  // not "base_sweep at :"
  EXPECT_EQ(names_in(out), (std::set<std::string>{"sweep.csv"}));
  EXPECT_EQ(first_line(out / "sweep.csv"), "earlier");
}

// A plotter that fails: exit 1 with gnuplot's message on one line; nothing committed.
TEST(Hostile, GnuplotFailureIsReportedAndNothingCommitted) {
  const fs::path bin = fake_gnuplot("fails", "echo \"line 3: undefined variable: foo\" >&2\necho more >&2\nexit 1\n");
  const fs::path out = fresh_dir("gpfail") / "out";
  const ToolRun r = run_tool({kFigure2, "--out", out.string(), "--set", "discretization.N=16"}, "", {path_with(bin)});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("gnuplot failed on profile.gp (exit status 1): line 3: undefined variable: foo more"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));  // created by this run, removed again, being empty
}

// 8. SIGTERM and SIGINT during a long computation: exit 128 + signal within a second, the
// staging directory removed, the earlier files untouched (unless rows were traced).
TEST(Hostile, SignalsStopARunCleanly) {
  for (const int sig : {SIGTERM, SIGINT}) {
    const fs::path out = fresh_dir("signal" + std::to_string(sig)) / "out";
    fs::create_directories(out);
    write_file(out / "neutral_curve.csv", "earlier\n");
    ToolRun r = start_tool({kSource + "/yaml/figure6.yaml", "--out", out.string()});
    // Wait until the run has its staging directory (it is computing then).
    for (int i = 0; i < 500 && leftovers(out).empty(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_FALSE(leftovers(out).empty());
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const auto t0 = std::chrono::steady_clock::now();
    ::kill(r.pid, sig);
    finish_tool(r, 30);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(r.exited);
    EXPECT_EQ(r.code, 128 + sig) << r.err;
    EXPECT_LT(took, 1.0);
    EXPECT_TRUE(leftovers(out).empty());
    // Before its first row a trace leaves the directory as it was; after it, the rows traced
    // (Scenes.NeutralCurveSignalKeepsTheTracedPart), which a fast machine reaches in 300 ms.
    if (fs::exists(out / "summary.json")) {
      EXPECT_EQ(names_in(out), (std::set<std::string>{".neutral_curve.manifest", "neutral_curve.csv", "switches.csv", "summary.json"}));
      EXPECT_EQ(first_line(out / "neutral_curve.csv").rfind("nubar,width,", 0), 0u);
    } else {
      EXPECT_EQ(names_in(out), (std::set<std::string>{"neutral_curve.csv"}));
      EXPECT_EQ(first_line(out / "neutral_curve.csv"), "earlier");
    }
  }
}

// 8. SIGTERM while gnuplot runs: gnuplot (here a stand-in that sleeps) is ended with the tool,
// and neither its partial picture nor its log is left.
TEST(Hostile, SignalDuringThePlotEndsThePlotter) {
  const fs::path pidfile = fresh_dir("gp_pid") / "pid";
  const fs::path bin = fake_gnuplot("sleeps", "echo $$ > " + pidfile.string() + "\nexec sleep 30\n");
  const fs::path out = fresh_dir("gpsignal") / "out";
  ToolRun r = start_tool({kFigure2, "--out", out.string(), "--set", "discretization.N=16"}, "", {path_with(bin)});
  for (int i = 0; i < 1000 && !fs::exists(pidfile); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(pidfile));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const pid_t gp = std::stoi(nc::testing::read_text(pidfile.string()));
  ::kill(r.pid, SIGTERM);
  finish_tool(r, 30);
  EXPECT_EQ(r.code, 128 + SIGTERM) << r.err;
  EXPECT_LT(r.seconds, 30.0);
  bool gone = false;
  for (int i = 0; i < 200 && !gone; ++i) {
    gone = ::kill(gp, 0) != 0;  // reaped by init once the tool has exited
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(gone) << "the plotter " << gp << " outlived the tool";
  EXPECT_FALSE(fs::exists(out));
}

// 9. Messages name the --set argument that caused them (the scene file was blamed, with a
// wrong line for the last), on one line.
TEST(Hostile, SetErrorsNameTheSetArgument) {
  expect_refused(run_tool({kFigure2, "--check", "--set", "wall.e_w.0=1"}), "--set wall.e_w.0=1: error:", {"'wall.e_w' is a value"});
  expect_refused(run_tool({kFigure2, "--check", "--set", "scene.x=1"}), "--set scene.x=1: error:", {"'scene' is a value"});
  expect_refused(run_tool({kFigure2, "--check", "--set", ".=0.5"}), "--set .=0.5: error:", {"not a key path"});
  expect_refused(run_tool({kFigure2, "--check", "--set", "state.nubr=0.2"}), "--set state.nubr=0.2: error:",
                 {"did you mean 'state.nubar'?"});
  expect_refused(run_tool({kFigure2, "--check", "--set", "material=0.2"}), "--set material=0.2: error:", {"group of keys"});
}

// 9. Deep nesting says where and what, not "bad file".
TEST(Hostile, DeepNestingNamesItsPosition) {
  const fs::path d = fresh_dir("deep");
  const std::string scene = write_file(d / "s.yaml", "scene: base_state\nstate: " + std::string(500, '[') + std::string(500, ']') + "\n");
  expect_refused(run_tool({scene, "--check"}), scene + ":2:", {"nested too deeply"});
  const std::string twenty = write_file(d / "t.yaml", "scene: base_state\nstate: " + std::string(20, '[') + std::string(20, ']') + "\n");
  expect_refused(run_tool({twenty, "--check"}), twenty + ":2:", {"nested more than 16 levels"});
}

// 9. Close matches are suggested for keys, scene kinds, problems and choices.
TEST(Hostile, DidYouMean) {
  const fs::path d = fresh_dir("hint");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"scene: base_state\nstate: {nubr: 0.1}\n", "did you mean 'state.nubar'?"},
      {"scene: base_state\nnubar: 0.1\n", "did you mean 'state.nubar'?"},
      {"scene: base_state\nwall: {nubar: 0.1}\n", "did you mean 'state.nubar'?"},
      {"scene: base_stat\n", "did you mean 'base_state'?"},
      {"scene: critical_point\nproblem: plane_poiseuile\n", "did you mean 'plane_poiseuille'?"},
      {"scene: base_state\ndiscretization: {method: chebychev}\n", "did you mean 'chebyshev'?"}};
  int k = 0;
  for (const auto& [text, hint] : cases) {
    const std::string scene = write_file(d / ("s" + std::to_string(k++) + ".yaml"), text);
    expect_refused(run_tool({scene, "--check"}), scene + ":", {hint});
  }
  // Nothing close: no guess, the list of known keys instead.
  const std::string far = write_file(d / "far.yaml", "scene: base_state\ncolour: red\n");
  const ToolRun r = run_tool({far, "--check"});
  EXPECT_EQ(r.err.find("did you mean"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("known here"), std::string::npos) << r.err;
}

// A parameter-naming key whose value the problem lacks was a std::logic_error (exit 1 after
// starting, or an abort in a check): refused as input.
TEST(Hostile, ParameterNamesCheckedAgainstTheProblem) {
  const fs::path d = fresh_dir("params");
  const std::string sweep = write_file(d / "a.yaml", "scene: base_sweep\nproblem: plane_poiseuille\nsweep: {from: 1, to: 2}\n");
  // sweep.parameter's default (nubar) is not plane Poiseuille's: the key is required there.
  expect_refused(run_tool({sweep, "--check"}), sweep + ":", {"missing required key 'sweep.parameter'"});
  const std::string crit = write_file(d / "b.yaml", "scene: critical_point\nproblem: plane_poiseuille\ncritical: {solve_for: width, K: 1}\n");
  expect_refused(run_tool({crit, "--check"}), crit + ":3:", {"not a parameter of problem plane_poiseuille"});
  const std::string trace = write_file(d / "c.yaml", "scene: neutral_curve\nneutral: {from: 0.1, to: 0.2, along: width}\n");
  expect_refused(run_tool({trace, "--check"}), trace + ":", {"must differ from 'neutral.along'"});
}
