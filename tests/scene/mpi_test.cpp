// Families over MPI ranks and threads (issue 13, items 3 and 4): a reduced family run serially,
// on two threads and with mpirun -np 2 writes the same files, byte for byte. Compiled only
// when CMake found mpiexec (NEUTRAL_MPIEXEC).
#ifdef NEUTRAL_MPIEXEC
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) names.insert(e.path().filename().string());
  return names;
}

// Runs `prefix neutral_curve SCENE --out DIR args`; returns DIR.
fs::path run(const std::string& prefix, const std::string& stem, const std::string& tag, const std::string& args) {
  const fs::path out = fs::temp_directory_path() / ("neutral_mpi_" + stem + "_" + tag);
  fs::remove_all(out);
  const std::string cmd = prefix + std::string(NEUTRAL_BINARY) + " " + NEUTRAL_SOURCE_DIR + "/yaml/" + stem + ".yaml --out " +
                          out.string() + " " + args + " > " + out.string() + ".log 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd << "\n" << bytes_of(out.string() + ".log");
  return out;
}

// Root needs the first flag, a machine with fewer free cores than ranks the second.
const std::string kMpirun = std::string(NEUTRAL_MPIEXEC) + " --allow-run-as-root --oversubscribe -np 2 ";

// summary.json with its wall-clock fields (keys ending in _seconds) left out: a run's own
// timing is the one thing that differs from run to run.
std::string without_seconds(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text);
  std::function<void(nlohmann::json&)> strip = [&](nlohmann::json& v) {
    if (v.is_object())
      for (auto it = v.begin(); it != v.end();) {
        const std::string& k = it.key();
        if (k.size() > 8 && k.compare(k.size() - 8, 8, "_seconds") == 0) {
          it = v.erase(it);
        } else {
          strip(*it++);
        }
      }
    else if (v.is_array())
      for (auto& e : v) strip(e);
  };
  strip(j);
  return j.dump();
}

void expect_same_files(const fs::path& serial, const fs::path& other) {
  const auto names = files_in(serial);
  EXPECT_EQ(names, files_in(other)) << other;
  for (const auto& n : names) {
    if (n == "summary.json") {
      EXPECT_EQ(without_seconds(bytes_of(serial / n)), without_seconds(bytes_of(other / n))) << n << " differs in " << other;
      continue;
    }
    EXPECT_TRUE(bytes_of(serial / n) == bytes_of(other / n)) << n << " differs in " << other;
  }
}

// Five cases: the reference curve with its gradient (nubar 0.08-0.1, its movement and
// prediction files), and the families e_p = 0.95 and 1 (no boundary there below width 40:
// stable, a short case), e_w = 0.5 and 0.6, as in Scenes.SensitivityFamilies (which pins their
// rows) plus e_w = 0.6. Serially, on two threads and on two ranks (each rank one case at a
// time, rank 0 besides handing them out): every file the same, byte for byte, summary.json but
// for its wall-clock seconds. (With the continuations, sensitivity.steps = 2, the files were
// the same too, by hand, in the mpi branch: 14 s CPU, too long for a test run three times.)
TEST(Mpi, SensitivityFamilySameFilesOnTwoRanksAndTwoThreads) {
  const std::string reduce =
      "--set neutral.from=0.08 --set neutral.to=0.1 --set neutral.mu_min=15 --set neutral.mu_max=40 "
      "--set discretization.N=32 --set neutral.n_K=16 --set 'sensitivity.e_p=[0.95, 1.0]' "
      "--set 'sensitivity.e_w=[0.5, 0.6]' --set sensitivity.steps=0";
  const fs::path serial = run("", "sensitivity", "serial", reduce + " --threads 1");
  ASSERT_TRUE(fs::exists(serial / "families.csv"));
  ASSERT_TRUE(fs::exists(serial / "movement.csv"));
  // Five cases, as the log says.
  EXPECT_NE(bytes_of(serial.string() + ".log").find("reference curve at the scene's values"), std::string::npos);
  expect_same_files(serial, run("", "sensitivity", "threads", reduce + " --threads 2"));
  expect_same_files(serial, run(kMpirun, "sensitivity", "ranks", reduce));
}

// One family failing on whichever rank takes it (e_p = 0.95: unstable at both ends of widths
// 35-40 at nubar 0.08, so no starting point; e_p = 1 is stable there, a result): exit status
// 1, rank 0 names the family and the reason, and nothing is written (--out not even created).
TEST(Mpi, AFailingFamilyFailsTheJobAndWritesNothing) {
  const fs::path out = fs::temp_directory_path() / "neutral_mpi_sensitivity_failing";
  fs::remove_all(out);
  const std::string cmd = "timeout 300 " + kMpirun + NEUTRAL_BINARY + " " + NEUTRAL_SOURCE_DIR +
                          "/yaml/sensitivity.yaml --out " + out.string() +
                          " --set neutral.from=0.08 --set neutral.to=0.1 --set neutral.mu_min=35 --set neutral.mu_max=40 "
                          "--set discretization.N=32 --set neutral.n_K=16 --set 'sensitivity.e_p=[0.95, 1.0]' "
                          "--set sensitivity.steps=0 --set sensitivity.gradient=false > " +
                          out.string() + ".log 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string log = bytes_of(out.string() + ".log");
  ASSERT_TRUE(WIFEXITED(status)) << log;
  EXPECT_EQ(WEXITSTATUS(status), 1) << log;
  EXPECT_NE(log.find("failed: sensitivity, e_p = 0.95: no starting point: still unstable at width = 40"), std::string::npos)
      << log;
  EXPECT_NE(log.find("(nothing written to " + out.string() + ")"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));
}

// A 2 x 2 contour map: four points, over two ranks.
TEST(Mpi, ContourMapSameFilesOnTwoRanks) {
  const std::string reduce =
      "--set map.n_x=2 --set map.n_y=2 --set map.n_K=8 --set map.x_max=0.4 --set map.y_min=0.04 "
      "--set discretization.N=32";
  const fs::path serial = run("", "contour_map", "serial", reduce + " --threads 1");
  ASSERT_TRUE(fs::exists(serial / "contour_map.csv"));
  expect_same_files(serial, run(kMpirun, "contour_map", "ranks", reduce));
}

#ifdef NEUTRAL_CASE_RANKS_PROBE
struct ProbeRun {
  int code = -1;
  std::string log;
};

// case_ranks_probe MODE on two ranks; `timeout` turns a job that hangs into exit 124 after 120 s
// (the probe's cases take 0.3 s each).
ProbeRun probe(const std::string& mode) {
  const fs::path log = fs::temp_directory_path() / ("neutral_mpi_probe_" + mode + ".log");
  const std::string cmd = "timeout 120 " + kMpirun + NEUTRAL_CASE_RANKS_PROBE + " " + mode + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, bytes_of(log)};
}

// A rank that fails outside a case must end the job, not leave the others waiting for it
// (issue 13): rank 1 failing before its first case (rank 0 stops handing out cases and fails
// with rank 1's message), rank 0 failing before its cases (it lets rank 1 go), and a case
// failing on whichever rank took it. Each ends with exit status 1, rank 0 printing the reason.
TEST(Mpi, AFailureOnOneRankEndsTheJob) {
  const ProbeRun ok = probe("ok");
  EXPECT_EQ(ok.code, 0) << ok.log;
  EXPECT_NE(ok.log.find("cases: 0 1 2 3"), std::string::npos) << ok.log;
  const std::pair<const char*, const char*> failing[] = {
      {"worker-fails-early", "failed: rank 1: rank 1's scene failed before its cases"},
      {"root-fails-early", "failed: rank 0's scene failed before its cases"},
      {"case-fails", "failed: case 1 failed"}};
  for (const auto& [mode, message] : failing) {
    const ProbeRun r = probe(mode);
    EXPECT_NE(r.code, 124) << mode << ": the job hung\n" << r.log;
    EXPECT_NE(r.code, 0) << mode << "\n" << r.log;
    EXPECT_NE(r.log.find(message), std::string::npos) << mode << "\n" << r.log;
  }
}
#endif

}  // namespace
#endif
