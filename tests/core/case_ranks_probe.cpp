// case_ranks_probe MODE: neutral_curve's handling of the ranks of an MPI job (src/app/
// neutral_curve.cpp) around a stand-in scene of four cases of 0.3 s each, for the MPI tests.
// MODE: ok; worker-fails-early (rank 1 fails before its first case); root-fails-early (rank 0
// fails before its cases); case-fails (case 1 fails, wherever it runs). Prints "cases: ..." and
// exits 0, or prints "failed: MESSAGE" on stderr and exits 1 (rank 0 only prints).
#include <chrono>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>

#include "neutral/core/parallel_cases.hpp"

namespace {

struct CaseRanks {
  CaseRanks(int* argc, char*** argv) { nc::init_case_ranks(argc, argv); }
  ~CaseRanks() { nc::finalize_case_ranks(); }
};

std::string scene(const std::string& mode) {
  const int rank = nc::case_rank();
  if (mode == "worker-fails-early" && rank == 1) throw std::runtime_error("rank 1's scene failed before its cases");
  if (mode == "root-fails-early" && rank == 0) throw std::runtime_error("rank 0's scene failed before its cases");
  const auto results = nc::run_cases(4, [&](std::size_t i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    if (mode == "case-fails" && i == 1) throw std::runtime_error("case 1 failed");
    return std::to_string(i);
  });
  std::string all;
  for (const auto& r : results) all += r + " ";
  return all;
}

}  // namespace

int main(int argc, char** argv) {
  const CaseRanks ranks(&argc, &argv);
  const std::string mode = argc > 1 ? argv[1] : "ok";
  if (nc::case_rank() != 0) {
    try {
      scene(mode);
    } catch (const nc::CasesServed&) {
      return 0;
    } catch (const std::exception& e) {
      nc::report_rank_failure(e.what());
      return 1;
    }
    nc::report_rank_failure("its scene ended without a case to compute");
    return 0;
  }
  try {
    const std::string r = scene(mode);
    nc::release_case_ranks();
    std::cout << "cases: " << r << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "failed: " << e.what() << "\n";
    nc::release_case_ranks();
    return 1;
  }
}
