#pragma once
// Independent cases of one run (a family of curves, a map's grid points, a table's
// resolutions) spread over the threads of this process and over the ranks of an MPI job.
//
// A scene hands run_cases() the number of cases and a function computing case i into bytes;
// it gets back every case's bytes, in case order, whatever ran where. Cases go out from one
// queue in order of falling estimated cost (the longest first, so the last to finish is a short
// one), one at a time to whichever worker is free: families differ in length, and a dynamic
// queue balances them without knowing by how much.
//
// Under mpirun (init_case_ranks found the launcher's environment) rank 0 is the queue: it
// computes cases in its own threads and hands the others out to ranks 1..P-1, which compute
// one case at a time, send its bytes back and, when the queue is empty, leave the scene by
// throwing CasesServed (they write nothing). Only rank 0's scene goes on to write the files, so
// they are those of a serial run byte for byte as long as compute(i) depends on i alone.
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace nc {

// MPI_Init_thread when the process was started by mpirun (Open MPI's or MPICH's environment);
// otherwise nothing: a plain run never touches MPI. Call once, at the start of main.
void init_case_ranks(int* argc, char*** argv);
// MPI_Finalize if init_case_ranks started MPI.
void finalize_case_ranks();
int case_rank();   // 0 without MPI
int case_ranks();  // 1 without MPI
// Rank 0's verdict (an int, e.g. an exit status) given to every rank: collective, call on all.
int share_from_root(int value);

// Threads computing cases in this process (--threads); at least 1; the machine's cores until
// set. With 1, a trace's audit scans its two symmetry classes one after the other too.
void set_case_threads(int n);
int case_threads();

// fn(0), ..., fn(count - 1): the fixed strands of one computation whose numbers must not depend
// on the threads (each strand its own work in its own order): each on its own thread, or one
// after the other where case_threads() is 1. fn must not throw: a strand keeps its failure for
// the caller to report in its own order.
void run_strands(std::size_t count, const std::function<void(std::size_t)>& fn);

// Thrown on ranks other than 0 once the queue is empty: the rank's part of the run is done.
struct CasesServed {};

// A failure outside any case must not leave another rank waiting for a message that never
// comes (a job that hangs instead of failing). On a rank other than 0, a failure before its
// first case (it never reached run_cases): report_rank_failure tells rank 0, whose run_cases
// hands out no further case, lets the cases already running finish and throws
// std::runtime_error "rank R: message" (rank 0 exits 1, writing nothing). On rank 0, a failure
// before its first run_cases: release_case_ranks answers every other rank's request for a case
// with "none", so each leaves its scene by CasesServed; it waits for each rank to reach its
// cases (or to report its own failure), which the ranks do after the same scene code rank 0
// ran. Both do nothing without MPI, or once run_cases has let the ranks go.
void report_rank_failure(const std::string& message);
void release_case_ranks();

struct CaseOptions {
  // Estimated cost of each case (any unit; empty: equal), for the order of the queue.
  std::vector<double> cost;
  // Called on rank 0 with each case's bytes, one call at a time: as they arrive, or with
  // `in_order` in case order, each case as soon as every earlier one is in (a log that reads
  // as a serial run's).
  std::function<void(std::size_t i, const std::string& bytes)> done;
  bool in_order = false;
  int threads = 0;  // 0: case_threads()
};

// compute(i) for every i < n; returns the bytes in case order. A case that throws: every case
// before it still runs, none after it starts, and run_cases throws std::runtime_error with the
// message of the first failed case (the one a serial run would have stopped at). On ranks
// other than 0 it never returns: it serves cases, then throws CasesServed.
std::vector<std::string> run_cases(std::size_t n, const std::function<std::string(std::size_t)>& compute,
                                   const CaseOptions& options = {});

}  // namespace nc
