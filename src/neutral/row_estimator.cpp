#include "neutral/neutral/row_estimator.hpp"

#include <chrono>
#include <ctime>

#include "neutral/core/parallel_cases.hpp"

namespace nc {

namespace {
double thread_cpu() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

bool same_row(const CurvePoint& a, const CurvePoint& b) {
  return a.along == b.along && a.mu == b.mu && a.K == b.K && a.omega == b.omega && a.symmetry == b.symmetry &&
         a.branch == b.branch && a.long_wave == b.long_wave && a.speed == b.speed;
}
}  // namespace

RowEstimator::RowEstimator(const PdeProblem& problem, const Grid& grid, std::vector<double> p, const TraceOptions& options,
                           std::vector<int> parameters)
    : problem_(problem),
      grid_(grid),
      p_(std::move(p)),
      options_(options),
      parameters_(std::move(parameters)),
      along_(trace_plane(problem, options).along),
      mu_(trace_plane(problem, options).mu),
      threaded_(case_threads() > 1) {}

// Left without finish() (an exception, a signal that stops the run): the rows not yet begun
// are dropped, so the run ends after the one each strand is on.
RowEstimator::~RowEstimator() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (Strand& s : strands_)
      if (s.queue.size() > 1) s.queue.erase(s.queue.begin() + 1, s.queue.end());
  }
  stop();
}

void RowEstimator::stop() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (Strand& s : strands_)
    if (s.thread.joinable()) s.thread.join();
}

// Both strands start warm from the first row's base state, solved cold once (curve_gradients'
// seed); the error strands from their own check grid's first state (NeutralPointChecker).
void RowEstimator::start(const CurvePoint& first) {
  const BaseState seed = gradient_seed(problem_, grid_, p_, along_, mu_, first);
  for (Strand& s : strands_) {
    s.gradients = std::make_unique<GradientStrand>(problem_, grid_, p_, along_, mu_, parameters_, seed);
    s.checks = std::make_unique<RowChecker>(problem_, grid_, p_, options_);
  }
  if (threaded_)
    for (Strand& s : strands_) s.thread = std::thread([this, &s] { run(s); });
  started_ = true;
}

RowEstimator::Done RowEstimator::work(Strand& s, size_t index, const CurvePoint& row) {
  Done d{index, row, {}, {}, nullptr, nullptr};
  double t = thread_cpu();
  try {
    d.gradient = s.gradients->row(row);
  } catch (...) {
    d.gradient_failed = std::current_exception();
  }
  const double t1 = thread_cpu();
  d.gradient_cpu = t1 - t;
  try {
    d.check = s.checks->row(row);
  } catch (...) {
    d.check_failed = std::current_exception();
  }
  d.check_cpu = thread_cpu() - t1;
  return d;
}

const RowEstimator::Done& RowEstimator::record(Strand& s, Done d) {
  cpu_ += d.gradient_cpu + d.check_cpu;
  s.done.push_back(std::move(d));
  return s.done.back();
}

void RowEstimator::run(Strand& s) {
  for (;;) {
    std::pair<size_t, CurvePoint> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !s.queue.empty(); });
      if (s.queue.empty()) return;  // stopping, and nothing left
      job = s.queue.front();
    }
    Done d = work(s, job.first, job.second);
    const std::lock_guard<std::mutex> lock(mutex_);
    s.queue.pop_front();
    record(s, std::move(d));
  }
}

void RowEstimator::update(const NeutralCurve& curve, TraceEvent event) {
  if (event != TraceEvent::Row || curve.points.empty()) return;
  const size_t i = curve.points.size() - 1;
  if (start_failed_) return;
  if (!started_) {
    // Not thrown into the trace: finish() reports it, where curve_gradients would have.
    try {
      start(curve.points.front());
    } catch (...) {
      start_failed_ = std::current_exception();
      return;
    }
  }
  Strand& s = strands_[i % 2];
  if (!threaded_) {
    record(s, work(s, i, curve.points[i]));
    return;
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    s.queue.emplace_back(i, curve.points[i]);
  }
  wake_.notify_all();
}

double RowEstimator::cpu_so_far() {
  const std::lock_guard<std::mutex> lock(mutex_);
  return cpu_;
}

RowEstimator::Result RowEstimator::finish(const NeutralCurve& curve) {
  const auto t0 = std::chrono::steady_clock::now();
  const size_t n = curve.points.size();
  Result out;
  if (start_failed_) std::rethrow_exception(start_failed_);
  if (n > 0 && !started_) start(curve.points.front());
  stop();  // the strands finish what they were given
  // Per row the strand's last work on it, if that was this row; the others done now, in order.
  std::vector<const Done*> at(n, nullptr);
  for (size_t i = 0; i < n; ++i) {
    Strand& s = strands_[i % 2];
    for (auto d = s.done.rbegin(); d != s.done.rend(); ++d)
      if (d->index == i) {
        if (same_row(d->row, curve.points[i])) at[i] = &*d;
        break;
      }
  }
  for (size_t i = 0; i < n; ++i)
    if (!at[i]) at[i] = &record(strands_[i % 2], work(strands_[i % 2], i, curve.points[i]));
  for (const Strand& s : strands_)
    for (const Done& d : s.done) out.gradient_cpu += d.gradient_cpu, out.errors.seconds += d.check_cpu;
  // As curve_gradients, then estimate_curve_errors, would throw.
  for (size_t i = 0; i < n; ++i) {
    if (at[i]->gradient_failed) std::rethrow_exception(at[i]->gradient_failed);
    if (!at[i]->gradient.converged) throw SolveError("boundary gradient: " + at[i]->gradient.message);
  }
  std::vector<RowCheck> checks(n);
  for (size_t i = 0; i < n; ++i) {
    if (at[i]->check_failed) std::rethrow_exception(at[i]->check_failed);
    checks[i] = at[i]->check;
    out.gradients.push_back(at[i]->gradient);
  }
  const double cpu = out.errors.seconds;
  out.errors = curve_errors(grid_, options_, curve, checks);
  out.errors.seconds = cpu;
  out.wait = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace nc
