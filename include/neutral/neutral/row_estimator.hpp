#pragma once
// The error estimates and boundary gradients of a curve's rows, computed while it is traced.
//
// A trace is mostly one thread: its bordered Newton and its competitors run on one core while
// the other waits for the next audit. The rows' estimates (estimate_curve_errors) and gradients
// (curve_gradients) need only the rows, so a RowEstimator takes each row as the trace accepts it
// (update, on the trace's on_update events) and works on it in one of two fixed strands, rows
// j, j + 2, ... by index, each warm from its own last row as those functions' strands are: on
// its own thread each, or, with case_threads() == 1, at the row's event. Every row a strand is
// given is done whatever happens to it later, so a strand's sequence of rows, and with it every
// number, is the same on any number of threads and under mpirun.
//
// finish() takes the final curve: a row that a later audit discarded, or that a branch switch
// replaced (same index, other values), is not used; a row no strand did is done then, by its
// strand. Results in curve order, failures thrown as the serial functions throw them: the first
// failed gradient in curve order, then the first failed estimate.
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "neutral/neutral/boundary_gradient.hpp"
#include "neutral/neutral/neutral_curve.hpp"
#include "neutral/neutral/neutral_errors.hpp"

namespace nc {

class RowEstimator {
 public:
  // parameters: as curve_gradients' (the first is usually `along`).
  RowEstimator(const PdeProblem& problem, const Grid& grid, std::vector<double> p, const TraceOptions& options,
               std::vector<int> parameters);
  ~RowEstimator();
  RowEstimator(const RowEstimator&) = delete;
  RowEstimator& operator=(const RowEstimator&) = delete;

  // The trace's on_update: a Row event hands the new last row to its strand.
  void update(const NeutralCurve& curve, TraceEvent event);

  struct Result {
    std::vector<BoundaryGradient> gradients;
    CurveErrors errors;  // errors.seconds: CPU seconds of the estimates
    double gradient_cpu = 0;  // CPU seconds of the gradients
    double wait = 0;          // wall seconds finish() waited and worked after the trace
  };
  Result finish(const NeutralCurve& curve);
  // CPU seconds of the rows done so far (gradients and estimates): what the trace's own CPU
  // time excludes.
  double cpu_so_far();

 private:
  struct Done {
    size_t index;
    CurvePoint row;
    BoundaryGradient gradient;
    RowCheck check;
    std::exception_ptr gradient_failed, check_failed;
    double gradient_cpu = 0, check_cpu = 0;
  };
  struct Strand {
    std::unique_ptr<GradientStrand> gradients;
    std::unique_ptr<RowChecker> checks;
    std::deque<std::pair<size_t, CurvePoint>> queue;
    std::deque<Done> done;  // a deque: finish() keeps pointers into it while it appends
    std::thread thread;
  };
  void start(const CurvePoint& first);
  Done work(Strand& s, size_t index, const CurvePoint& row);
  // Appends d to s.done and counts its CPU (under mutex_ where threaded).
  const Done& record(Strand& s, Done d);
  void run(Strand& s);
  void stop();

  const PdeProblem& problem_;
  const Grid& grid_;
  std::vector<double> p_;
  const TraceOptions& options_;
  std::vector<int> parameters_;
  int along_, mu_;
  bool threaded_;
  Strand strands_[2];
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  double cpu_ = 0;  // of the rows done, under mutex_
  bool started_ = false;
  std::exception_ptr start_failed_;  // the seed's failure, thrown by finish()
};

}  // namespace nc
