// Families over MPI ranks and threads (issue 13, items 3 and 4): a reduced family run serially,
// on two threads and with mpirun -np 2 writes the same files, byte for byte. Compiled only
// when CMake found mpiexec (NEUTRAL_MPIEXEC).
#ifdef NEUTRAL_MPIEXEC
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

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

void expect_same_files(const fs::path& serial, const fs::path& other) {
  const auto names = files_in(serial);
  EXPECT_EQ(names, files_in(other)) << other;
  for (const auto& n : names) EXPECT_TRUE(bytes_of(serial / n) == bytes_of(other / n)) << n << " differs in " << other;
}

// Four cases, the families e_p = 0.95 and 1 (no boundary there below width 40: stable, a short
// case), e_w = 0.5 and 0.6, as in Scenes.SensitivityFamilies (which pins their rows) plus e_w =
// 0.6: 5 s CPU serially. (With the continuations, sensitivity.steps = 2, the files were the
// same too, by hand: 14 s CPU, too long for a test run three times.) Since the merge with the
// sensitivity scene's rewrite around the gradient, that scene's families run on rank 0 alone
// (the loop is not yet through run_cases): the files must still be the same, and are.
TEST(Mpi, SensitivityFamilySameFilesOnTwoRanksAndTwoThreads) {
  const std::string reduce =
      "--set neutral.from=0.08 --set neutral.to=0.1 --set neutral.mu_min=15 --set neutral.mu_max=40 "
      "--set discretization.N=32 --set neutral.n_K=16 --set 'sensitivity.e_p=[0.95, 1.0]' "
      "--set 'sensitivity.e_w=[0.5, 0.6]' --set sensitivity.steps=0 --set sensitivity.gradient=false";
  const fs::path serial = run("", "sensitivity", "serial", reduce + " --threads 1");
  ASSERT_TRUE(fs::exists(serial / "families.csv"));
  expect_same_files(serial, run("", "sensitivity", "threads", reduce + " --threads 2"));
  expect_same_files(serial, run(kMpirun, "sensitivity", "ranks", reduce));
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

}  // namespace
#endif
