#include "neutral/core/parallel_cases.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <numeric>
#include <thread>

namespace nc {
namespace {

bool mpi_started = false;
bool workers_released = false;  // the first run_cases under MPI stops every other rank
int rank_ = 0, ranks_ = 1;
// Until set_case_threads (neutral_curve's --threads): the machine's cores, as the tracer's audits
// had before they asked (benchmarks and tests call the engine directly).
int threads_ = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

// A rank's message to rank 0: the case index (-1: ready for a first case; -2: failed before
// it, leaving), 1 if it succeeded, then the case's bytes (its error message if it failed).
constexpr int kTagResult = 1, kTagTask = 2, kTagFinal = 3;
constexpr std::int64_t kReady = -1, kLeaving = -2;

std::string pack(std::int64_t index, bool ok, const std::string& bytes) {
  std::string m(sizeof index + 1, '\0');
  std::memcpy(&m[0], &index, sizeof index);
  m[sizeof index] = ok ? 1 : 0;
  return m + bytes;
}

// One case, its exception turned into a message (a worker rank must report it, not die of it).
bool compute_one(const std::function<std::string(std::size_t)>& compute, std::size_t i, std::string& out) {
  try {
    out = compute(i);
    return true;
  } catch (const std::exception& e) {
    out = e.what();
  } catch (...) {
    out = "unknown error in case " + std::to_string(i);
  }
  return false;
}

// Until rank 0's message with `tag` is there, asleep between polls: a blocking MPI call waits
// by spinning a core (Open MPI's MPI_Recv, and the fence in MPI_Finalize), which rank 0's own
// cases need on a machine with as many cores as ranks.
void wait_for(int tag, int poll_ms = 1) {
  for (int flag = 0;;) {
    MPI_Iprobe(0, tag, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
    if (flag) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(poll_ms));
  }
}

[[noreturn]] void serve_rank_zero(const std::function<std::string(std::size_t)>& compute) {
  std::int64_t index = kReady;
  bool ok = true;
  std::string bytes;
  for (;;) {
    std::string m = pack(index, ok, bytes);
    MPI_Send(m.data(), static_cast<int>(m.size()), MPI_BYTE, 0, kTagResult, MPI_COMM_WORLD);
    wait_for(kTagTask);
    MPI_Recv(&index, 1, MPI_INT64_T, 0, kTagTask, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (index < 0) throw CasesServed{};
    ok = compute_one(compute, static_cast<std::size_t>(index), bytes);
  }
}

// One message from any rank to rank 0 (polled, not a blocking receive: Open MPI's blocking
// wait spins a core that rank 0's own cases need). Returns false if none is waiting.
bool receive_result(int& source, std::int64_t& index, bool& ok, std::string& bytes) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return false;
  int count = 0;
  MPI_Get_count(&st, MPI_BYTE, &count);
  std::string msg(static_cast<std::size_t>(count), '\0');
  MPI_Recv(&msg[0], count, MPI_BYTE, st.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  source = st.MPI_SOURCE;
  std::memcpy(&index, msg.data(), sizeof index);
  ok = msg[sizeof index] != 0;
  bytes = msg.substr(sizeof index + 1);
  return true;
}

}  // namespace

void report_rank_failure(const std::string& message) {
  if (!mpi_started || ranks_ < 2 || rank_ == 0 || workers_released) return;
  workers_released = true;
  const std::string m = pack(kLeaving, false, message);
  // No answer is awaited: rank 0 sends nothing to a rank that left.
  MPI_Send(m.data(), static_cast<int>(m.size()), MPI_BYTE, 0, kTagResult, MPI_COMM_WORLD);
}

void release_case_ranks() {
  if (!mpi_started || ranks_ < 2 || rank_ != 0 || workers_released) return;
  workers_released = true;
  for (int waiting = ranks_ - 1; waiting > 0;) {
    int source = 0;
    std::int64_t index = 0;
    bool ok = false;
    std::string bytes;
    if (!receive_result(source, index, ok, bytes)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    --waiting;
    if (index == kLeaving) continue;
    const std::int64_t none = -1;
    MPI_Send(&none, 1, MPI_INT64_T, source, kTagTask, MPI_COMM_WORLD);
  }
}

void init_case_ranks(int* argc, char*** argv) {
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
  if (!launched || mpi_started) return;
  // Only the main thread calls MPI (rank 0's own cases run in other threads).
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  mpi_started = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks_);
}

void finalize_case_ranks() {
  if (!mpi_started) return;
  // A rank done before rank 0 (its cases served, or a scene it has no part in) waits here, not
  // in MPI_Finalize, until rank 0 ends too.
  if (ranks_ > 1 && rank_ == 0) {
    for (int r = 1; r < ranks_; ++r) MPI_Send(nullptr, 0, MPI_BYTE, r, kTagFinal, MPI_COMM_WORLD);
  } else if (ranks_ > 1) {
    wait_for(kTagFinal, 10);
    MPI_Recv(nullptr, 0, MPI_BYTE, 0, kTagFinal, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  }
  MPI_Finalize();
  mpi_started = false;
}

int case_rank() { return rank_; }
int case_ranks() { return ranks_; }

int share_from_root(int value) {
  if (mpi_started && ranks_ > 1) MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return value;
}

void set_case_threads(int n) { threads_ = std::max(1, n); }
int case_threads() { return threads_; }

void run_strands(std::size_t count, const std::function<void(std::size_t)>& fn) {
  if (case_threads() > 1 && count > 1) {
    std::vector<std::thread> others;
    for (std::size_t j = 1; j < count; ++j) others.emplace_back(fn, j);
    fn(0);
    for (auto& t : others) t.join();
  } else {
    for (std::size_t j = 0; j < count; ++j) fn(j);
  }
}

std::vector<std::string> run_cases(std::size_t n, const std::function<std::string(std::size_t)>& compute,
                                   const CaseOptions& options) {
  const bool spread = mpi_started && ranks_ > 1 && !workers_released;
  if (spread && rank_ != 0) serve_rank_zero(compute);

  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (options.cost.size() == n)
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return options.cost[a] > options.cost[b]; });
  std::vector<std::string> results(n), errors(n);
  std::vector<char> arrived(n, 0);
  std::mutex m;
  std::size_t next = 0, first_failed = n, next_done = 0;
  auto take = [&]() -> std::int64_t {
    std::lock_guard<std::mutex> lock(m);
    while (next < order.size()) {
      const std::size_t i = order[next++];
      if (i < first_failed) return static_cast<std::int64_t>(i);
    }
    return -1;
  };
  auto finish = [&](std::size_t i, bool ok, std::string bytes) {
    std::lock_guard<std::mutex> lock(m);
    if (!ok) {
      errors[i] = std::move(bytes);
      first_failed = std::min(first_failed, i);
      return;
    }
    results[i] = std::move(bytes);
    arrived[i] = 1;
    if (!options.done) return;
    if (!options.in_order) {
      options.done(i, results[i]);
      return;
    }
    for (; next_done < n && arrived[next_done]; ++next_done) options.done(next_done, results[next_done]);
  };
  auto local_worker = [&] {
    for (std::int64_t i = take(); i >= 0; i = take()) {
      std::string bytes;
      const bool ok = compute_one(compute, static_cast<std::size_t>(i), bytes);
      finish(static_cast<std::size_t>(i), ok, std::move(bytes));
    }
  };

  const int threads = std::max(1, options.threads > 0 ? options.threads : threads_);
  // Without MPI the calling thread is one of the workers; under MPI it is rank 0's dispatcher.
  std::vector<std::thread> pool;
  for (int t = spread ? 0 : 1; t < threads; ++t) pool.emplace_back(local_worker);
  if (!spread) {
    local_worker();
  } else {
    workers_released = true;
    int active = ranks_ - 1;
    std::string rank_failure;  // the first rank that left before its first case, and why
    // Polls 1 ms apart after a message, up to 8 ms apart while none comes: a free rank waits at
    // most that for its next case, and a long case costs rank 0 about 125 polls a second (at
    // 1 ms throughout, they took about 0.9% of rank 0's wall time in CPU, docs/performance.md).
    int poll_ms = 1;
    while (active > 0) {
      int source = 0;
      std::int64_t index = 0;
      bool ok = false;
      std::string bytes;
      if (!receive_result(source, index, ok, bytes)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(poll_ms));
        poll_ms = std::min(8, 2 * poll_ms);
        continue;
      }
      poll_ms = 1;
      if (index == kLeaving) {
        --active;
        if (rank_failure.empty()) rank_failure = "rank " + std::to_string(source) + ": " + bytes;
        std::lock_guard<std::mutex> lock(m);
        next = order.size();  // no case starts after this, here or elsewhere
        continue;
      }
      if (index >= 0) finish(static_cast<std::size_t>(index), ok, std::move(bytes));
      const std::int64_t task = take();
      MPI_Send(&task, 1, MPI_INT64_T, source, kTagTask, MPI_COMM_WORLD);
      if (task < 0) --active;
    }
    if (!rank_failure.empty()) {
      for (auto& t : pool) t.join();
      throw std::runtime_error(rank_failure);
    }
  }
  for (auto& t : pool) t.join();
  if (first_failed < n) throw std::runtime_error(errors[first_failed]);
  return results;
}

}  // namespace nc
