// Google Benchmark: the building blocks of the tool at the default resolution (Chebyshev
// N = 48 unless stated), granular channel at point A (nubar, width) = (0.15, 33.3), e_w = 0.5.
// Build with -DNEUTRAL_BUILD_BENCH=ON; run build/bench/neutral_bench.
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>

#include <sys/resource.h>

#include "base_fixture.hpp"
#include "neutral/core/memory.hpp"
#include "neutral/core/parallel_cases.hpp"
#include "neutral/core/work_counters.hpp"
#include "neutral/neutral/boundary_gradient.hpp"
#include "neutral/neutral/brute_force.hpp"
#include "neutral/neutral/neutral_curve.hpp"
#include "neutral/neutral/neutral_errors.hpp"
#include "neutral/neutral/row_estimator.hpp"
#include "plane_poiseuille/plane_poiseuille.hpp"
#include "neutral/neutral/neutral_system.hpp"
#include "neutral/stability/long_wave.hpp"
#include "neutral/stability/pencil_cache.hpp"
#include "neutral/stability/stability_point.hpp"

using namespace nc;
using namespace nc::granular;

namespace {
const GranularChannel problem;
const std::vector<double> kPointA = nc::testing::granular_params(0.15, 33.3, 0.5);

void BaseStateSolve(benchmark::State& state) {
  const BaseSystem s(problem, make_chebyshev_grid(static_cast<int>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(solve_base_state(s, kPointA));
}
BENCHMARK(BaseStateSolve)->Arg(32)->Arg(48)->Arg(64)->Unit(benchmark::kMillisecond);

void Linearize(benchmark::State& state) {
  const BaseSystem s(problem, make_chebyshev_grid(48));
  const BaseState st = solve_base_state(s, kPointA);
  for (auto _ : state) benchmark::DoNotOptimize(linearize(s, st));
}
BENCHMARK(Linearize)->Unit(benchmark::kMillisecond);

void DenseSpectrumOneClass(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const BaseSystem s(problem, make_chebyshev_grid(N));
  const BaseState st = solve_base_state(s, kPointA);
  const ClassPencil c = restrict_to_class(linearize(s, st), problem, N, Symmetry::Symmetric);
  for (auto _ : state) benchmark::DoNotOptimize(generalized_eigen(c.pencil.L(0.68), c.pencil.B.cast<cd>(), false, false));
}
BENCHMARK(DenseSpectrumOneClass)->Arg(32)->Arg(48)->Arg(64)->Unit(benchmark::kMillisecond);

// One class of a tracer's audit: the least stable resolved mode at each of 40 K from 0.01
// to 8 (log-spaced), screening spectra at N = 48 with the 1.5 N check (figure 6's audit grid).
void AuditScanOneClass(benchmark::State& state) {
  const StabilityPoint pt(problem, make_chebyshev_grid(48), kPointA, true, true);
  for (auto _ : state)
    for (int k = 0; k < 40; ++k) {
      Mode unresolved;
      benchmark::DoNotOptimize(pt.dispersion().modes(0.01 * std::pow(800.0, k / 39.0), Symmetry::Symmetric, 1, false, &unresolved));
    }
}
BENCHMARK(AuditScanOneClass)->Unit(benchmark::kMillisecond);

void PhysicalModesWithCheck(benchmark::State& state) {
  const StabilityPoint pt(problem, make_chebyshev_grid(48), kPointA);
  for (auto _ : state) benchmark::DoNotOptimize(pt.dispersion().modes(0.68, Symmetry::Symmetric, 3));
}
BENCHMARK(PhysicalModesWithCheck)->Unit(benchmark::kMillisecond);

// Finite differences (order 4) above kSparseFrom through the sparse path: the base states at N
// and 1.5 N by the sparse Newton (BaseStateSparseFd), then the three least stable symmetric
// modes at K = 0.68, refined from the shift grid fd N = 200 by sparse LUs (SparseFdModes, the
// StabilityPoint built once outside the loop). Cost should grow about linearly in N.
void BaseStateSparseFd(benchmark::State& state) {
  const BaseSystem s(problem, make_fd_grid(static_cast<int>(state.range(0)), 4));
  for (auto _ : state) benchmark::DoNotOptimize(solve_base_state(s, kPointA));
}
BENCHMARK(BaseStateSparseFd)->Arg(500)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);

void SparseFdModes(benchmark::State& state) {
  const StabilityPoint pt(problem, make_fd_grid(static_cast<int>(state.range(0)), 4), kPointA);
  const long lus = work_counters().sparse_lus, dense = work_counters().dense_spectra;
  for (auto _ : state) benchmark::DoNotOptimize(pt.dispersion().modes(0.68, Symmetry::Symmetric, 3));
  state.counters["sparse_lus"] = (work_counters().sparse_lus - lus) / static_cast<double>(state.iterations());
  state.counters["dense_spectra"] = (work_counters().dense_spectra - dense) / static_cast<double>(state.iterations());
}
BENCHMARK(SparseFdModes)->Arg(500)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);

// The work of one benchmark iteration, from the process's work counters.
struct WorkSnapshot {
  long base_solves, base_jacobians, linearizations, bordered_lus, dense_spectra, shift_inverts;
  WorkSnapshot() {
    const WorkCounters& w = work_counters();
    base_solves = w.base_solves, base_jacobians = w.base_jacobians, linearizations = w.linearizations,
    bordered_lus = w.bordered_lus, dense_spectra = w.dense_spectra, shift_inverts = w.shift_inverts;
  }
  void report(benchmark::State& state) const {
    const WorkSnapshot now;
    const double n = static_cast<double>(state.iterations());
    state.counters["base_solves"] = (now.base_solves - base_solves) / n;
    state.counters["base_jacobians"] = (now.base_jacobians - base_jacobians) / n;
    state.counters["linearizations"] = (now.linearizations - linearizations) / n;
    state.counters["bordered_lus"] = (now.bordered_lus - bordered_lus) / n;
    state.counters["dense_spectra"] = (now.dense_spectra - dense_spectra) / n;
    state.counters["shift_inverts"] = (now.shift_inverts - shift_inverts) / n;
  }
};

// One bordered critical point (omega, K, width) at nubar = 0.15 from a start off in width by
// range(0) percent (2: the benchmark of sessions 1-3; 1: issue 9's target). Fresh: a new
// NeutralSystem and cache each time, so the base state at the start is solved cold from the
// problem's guess. Counters: the work per point.
// Point A's neutral point on g, solved once from the dense dominant mode: what the
// critical-point benchmarks start from, 1% or 2% off in width.
struct PointA {
  Symmetry symmetry;
  Eigen::VectorXcd dense_right, dense_left;    // the QZ eigenvectors (a cold start's borders)
  Eigen::VectorXcd solved_right, solved_left;  // the converged borders (a warm start's)
  NeutralPoint exact;
};
PointA neutral_point_A(const Grid& g) {
  const StabilityPoint pt(problem, g, kPointA);
  const Mode m = least_stable(pt.dispersion(), 0.68);
  const auto raw = pt.dispersion().raw(0.68, m.symmetry, true);
  const Eigenpair& e = nearest_eigenpair(raw, m.omega);
  NeutralSystem ns(problem, g, kPointA, kWidth, m.symmetry);
  ns.set_borders(e.right, e.left);
  const NeutralPoint exact = ns.solve(Eigen::Vector3d(m.omega.imag(), 0.68, 33.3));
  return {m.symmetry, e.right, e.left, ns.right_border(), ns.left_border(), exact};
}

void critical_point(benchmark::State& state, int N) {
  const double off = 1.0 + 0.01 * static_cast<double>(state.range(0));
  const Grid g = make_chebyshev_grid(N);
  const PointA a = neutral_point_A(g);
  const NeutralPoint& exact = a.exact;
  const WorkSnapshot before;
  for (auto _ : state) {
    NeutralSystem fresh(problem, g, kPointA, kWidth, a.symmetry);
    fresh.set_borders(a.dense_right, a.dense_left);
    benchmark::DoNotOptimize(fresh.solve(Eigen::Vector3d(exact.omega, exact.K, off * exact.mu)));
  }
  before.report(state);
}
void CriticalPoint(benchmark::State& state) { critical_point(state, 48); }
BENCHMARK(CriticalPoint)->Arg(2)->Arg(1)->Unit(benchmark::kMillisecond);
// The same at N = 64, the resolution of BruteForceBoundaryPoint (the per-point ratio).
void CriticalPointN64(benchmark::State& state) { critical_point(state, 64); }
BENCHMARK(CriticalPointN64)->Arg(1)->Unit(benchmark::kMillisecond);

// The same from a warm start, as the tracer meets it: the cache holds the base state solved at
// the start width (a neighbouring point's), the borders are the last point's eigenvectors.
void CriticalPointWarm(benchmark::State& state) {
  const double off = 1.0 + 0.01 * static_cast<double>(state.range(0));
  const Grid g = make_chebyshev_grid(48);
  const PointA a = neutral_point_A(g);
  const NeutralPoint& exact = a.exact;
  std::vector<double> start = kPointA;
  start[kWidth] = off * exact.mu;
  const BaseSystem system(problem, g);
  const BaseState warm = solve_base_state(system, start);
  const WorkSnapshot before;
  for (auto _ : state) {
    NeutralSystem fresh(problem, g, kPointA, kWidth, a.symmetry);
    fresh.cache().insert(warm);
    fresh.set_borders(a.solved_right, a.solved_left);
    benchmark::DoNotOptimize(fresh.solve(Eigen::Vector3d(exact.omega, exact.K, off * exact.mu)));
  }
  before.report(state);
}
BENCHMARK(CriticalPointWarm)->Arg(1)->Unit(benchmark::kMillisecond);

// One brute-force point of the contour map: dominant growth over 20 K and both classes.
void BruteForcePoint(benchmark::State& state) {
  std::vector<double> Ks;
  for (int k = 0; k < 20; ++k) Ks.push_back(0.01 * std::pow(800.0, k / 19.0));
  const Grid g = make_chebyshev_grid(48);
  for (auto _ : state) benchmark::DoNotOptimize(dominant_growth(problem, g, kPointA, Ks));
}
BENCHMARK(BruteForcePoint)->Unit(benchmark::kMillisecond);

// The Orr-Sommerfeld critical point (Re, alpha) by the same bordered system, N = 64, from
// Re = 5800, alpha = 1.02 (target of issue 5: 1e-9 relative in under 20 ms; N = 64 agrees
// with N = 80 to 1e-10).
void OrrSommerfeldCriticalPoint(benchmark::State& state) {
  const poiseuille::PlanePoiseuille os;
  const Grid g = make_chebyshev_grid(64);
  const std::vector<double> p = {5800.0};
  const Symmetry s = Symmetry::Symmetric;
  const WorkSnapshot before;
  for (auto _ : state) benchmark::DoNotOptimize(solve_critical_point(os, g, p, poiseuille::kRe, 1.02, &s));
  before.report(state);
}
BENCHMARK(OrrSommerfeldCriticalPoint)->Unit(benchmark::kMillisecond);

// yaml/figure6.yaml's whole boundary: nubar 0.05 -> 0.6, N = 64, audits every 0.1 over 40 K
// (one run); counters: rows, and the work of the run (work_counters()).
TraceOptions figure6_options() { return nc::testing::nubar_trace(0.05, 0.6, 8, 60, 0.1, 0.02, 40); }
void Figure6Boundary(benchmark::State& state) {
  const Grid g = make_chebyshev_grid(64);
  const WorkSnapshot work;
  for (auto _ : state) {
    const NeutralCurve c = trace_neutral_curve(problem, g, nc::testing::granular_params(0.05, 33.3, 0.5), figure6_options());
    state.counters["points"] = static_cast<double>(c.points.size());
    state.counters["audits"] = c.safety_checks;
    state.counters["scan_cpu_s"] = c.scan_cpu;
    state.counters["competitor_cpu_s"] = c.competitor_cpu;
    state.counters["total_cpu_s"] = c.total_cpu;
    if (!c.complete) state.SkipWithError(c.message.c_str());
  }
  work.report(state);
}
BENCHMARK(Figure6Boundary)->Iterations(1)->Unit(benchmark::kSecond);

// The figure 6 scene's computation without its files: the boundary traced with every row's
// gradient (nubar and the five material and wall parameters) and error estimate computed beside
// it (RowEstimator, two strands on their own threads), then finished. Counters: the trace's
// wall, the wall finish() adds after it, the process's peak resident memory (run it alone,
// --benchmark_filter=Figure6BoundaryWithEstimates: the peak is the process's).
double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

void Figure6BoundaryWithEstimates(benchmark::State& state) {
  const Grid g = make_chebyshev_grid(64);
  const auto p = nc::testing::granular_params(0.05, 33.3, 0.5);
  std::vector<int> params = {kNubar};
  for (int k : gradient_parameters(problem)) params.push_back(k);
  for (auto _ : state) {
    TraceOptions o = figure6_options();
    RowEstimator e(problem, g, p, o, params);
    o.on_update = [&e](const NeutralCurve& c, TraceEvent ev) { e.update(c, ev); };
    const auto w0 = std::chrono::steady_clock::now();
    const NeutralCurve c = trace_neutral_curve(problem, g, p, o);
    const auto w1 = std::chrono::steady_clock::now();
    if (!c.complete) {
      state.SkipWithError(c.message.c_str());
      break;
    }
    const RowEstimator::Result r = e.finish(c);
    const auto w2 = std::chrono::steady_clock::now();
    state.counters["points"] = static_cast<double>(c.points.size());
    state.counters["trace_wall_s"] = std::chrono::duration<double>(w1 - w0).count();
    state.counters["after_wall_s"] = std::chrono::duration<double>(w2 - w1).count();
    state.counters["gradient_cpu_s"] = r.gradient_cpu;
    state.counters["errors_cpu_s"] = r.errors.seconds;
    state.counters["largest_error"] = r.errors.largest;
  }
  state.counters["peak_rss_mb"] = peak_rss_mb();
}
BENCHMARK(Figure6BoundaryWithEstimates)->Iterations(1)->Unit(benchmark::kSecond);

// The cost of the error estimates of that boundary (every row and switch re-converged on the
// check grid N = 96, neutral_errors.hpp) against the trace itself: wall and CPU seconds of
// each (CPU: the process's, both audit threads included) and their ratios (target <= 0.3).
void boundary_errors(benchmark::State& state, const Grid& g, const TraceOptions& o) {
  const auto p = nc::testing::granular_params(0.05, 33.3, 0.5);
  for (auto _ : state) {
    const auto w0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const NeutralCurve c = trace_neutral_curve(problem, g, p, o);
    const auto w1 = std::chrono::steady_clock::now();
    const std::clock_t c1 = std::clock();
    if (!c.complete) {
      state.SkipWithError(c.message.c_str());
      break;
    }
    const CurveErrors e = estimate_curve_errors(problem, g, p, o, c);
    const auto w2 = std::chrono::steady_clock::now();
    const std::clock_t c2 = std::clock();
    const double trace_wall = std::chrono::duration<double>(w1 - w0).count(), err_wall = std::chrono::duration<double>(w2 - w1).count();
    const double trace_cpu = double(c1 - c0) / CLOCKS_PER_SEC, err_cpu = double(c2 - c1) / CLOCKS_PER_SEC;
    state.counters["points"] = static_cast<double>(c.points.size());
    state.counters["trace_wall_s"] = trace_wall;
    state.counters["errors_wall_s"] = err_wall;
    state.counters["trace_cpu_s"] = trace_cpu;
    state.counters["errors_cpu_s"] = err_cpu;
    state.counters["ratio_wall"] = err_wall / trace_wall;
    state.counters["ratio_cpu"] = err_cpu / trace_cpu;
    state.counters["largest_error"] = e.largest;
  }
}
void Figure6BoundaryErrors(benchmark::State& state) { boundary_errors(state, make_chebyshev_grid(64), figure6_options()); }
BENCHMARK(Figure6BoundaryErrors)->Iterations(1)->Unit(benchmark::kSecond);
// The same on finite differences (order 4, N = range(0), check grid 1.5 N), over the part of
// figure 6 the tracer completes on fd grids: nubar 0.05 to 0.24, the S branch up to the S -> A
// switch (beyond it fd stops at the A -> long-wave switch, docs/validation.md).
void Figure6BoundaryErrorsFd(benchmark::State& state) {
  boundary_errors(state, make_fd_grid(static_cast<int>(state.range(0)), 4),
                  nc::testing::nubar_trace(0.05, 0.24, 8, 60, 0.1, 0.02, 40));
}
BENCHMARK(Figure6BoundaryErrorsFd)->Arg(96)->Iterations(1)->Unit(benchmark::kSecond);
// A trace, then the boundary's gradient at every row in the five material and wall parameters
// and in nubar (curve_gradients, the neutral_curve scene's post-pass) on `threads` threads,
// timed apart in the same run: the counter `ratio` is gradient / trace (issue 13: at most 0.2)
// in wall time, `ratio_cpu` in process CPU time (every thread counted; the fairer one on a
// shared machine). The trace runs with the threads too (its audits' two symmetry classes).
void gradient_cost(benchmark::State& state, const Grid& g, const std::vector<double>& p, const TraceOptions& o,
                   int threads) {
  std::vector<int> params = {kNubar};
  for (int k : gradient_parameters(problem)) params.push_back(k);
  const int threads_before = case_threads();
  set_case_threads(threads);
  for (auto _ : state) {
    const WorkCounters& w = work_counters();
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const NeutralCurve c = trace_neutral_curve(problem, g, p, o);
    const auto t1 = std::chrono::steady_clock::now();
    const std::clock_t c1 = std::clock();
    if (!c.complete) state.SkipWithError(c.message.c_str());
    const long l0 = w.linearizations, b0 = w.bordered_lus, d0 = w.dense_spectra, s0 = w.base_solves;
    const auto grads = curve_gradients(problem, g, p, kNubar, kWidth, c, params);
    const auto t2 = std::chrono::steady_clock::now();
    const std::clock_t c2 = std::clock();
    state.counters["trace_cpu_s"] = double(c1 - c0) / CLOCKS_PER_SEC;
    state.counters["gradient_cpu_s"] = double(c2 - c1) / CLOCKS_PER_SEC;
    state.counters["ratio_cpu"] = double(c2 - c1) / double(c1 - c0);
    const double trace = std::chrono::duration<double>(t1 - t0).count(), grad = std::chrono::duration<double>(t2 - t1).count();
    int long_wave = 0;
    for (const auto& pt : c.points) long_wave += pt.long_wave;
    state.counters["points"] = static_cast<double>(c.points.size());
    state.counters["long_wave_points"] = long_wave;
    state.counters["trace_s"] = trace;
    state.counters["gradient_s"] = grad;
    state.counters["ratio"] = grad / trace;
    state.counters["gradient_linearizations"] = static_cast<double>(w.linearizations - l0);
    state.counters["gradient_bordered_lus"] = static_cast<double>(w.bordered_lus - b0);
    state.counters["gradient_dense_spectra"] = static_cast<double>(w.dense_spectra - d0);
    state.counters["gradient_base_solves"] = static_cast<double>(w.base_solves - s0);
    benchmark::DoNotOptimize(grads.data());
  }
  set_case_threads(threads_before);
}
// The figure 6 trace (nubar 0.05 -> 0.6, N = 64) on the machine's threads.
void Figure6BoundaryGradient(benchmark::State& state) {
  gradient_cost(state, make_chebyshev_grid(64), nc::testing::granular_params(0.05, 33.3, 0.5), figure6_options(),
                case_threads());
}
BENCHMARK(Figure6BoundaryGradient)->Iterations(1)->Unit(benchmark::kSecond);
// A short trace with both kinds of row, on range(0) threads: nubar 0.27 -> 0.34 at N = 48, the
// A branch (finite K) to its A -> long-wave switch near 0.304 and long-wave rows past it.
void ShortTraceGradient(benchmark::State& state) {
  gradient_cost(state, make_chebyshev_grid(48), nc::testing::granular_params(0.27, 45, 0.5),
                nc::testing::nubar_trace(0.27, 0.34, 30, 70, 0.04, 0.02, 20), static_cast<int>(state.range(0)));
}
BENCHMARK(ShortTraceGradient)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond);

// da2/dwidth of the mass mode at the long-wave row near point B (nubar 0.35, width 22.846,
// N = 64), the tracer's long-wave Jacobian: Exact is the class pencil's derivative by
// second-order AD and the expansion's forward mode with its LU (what LongWaveAdapter does);
// OneSided is what it did before, a moved pencil and a second expansion (two LUs), h = 1e-7.
// Both from the cached base state and pencil, the value's expansion included.
struct LongWaveRow {
  PencilCache cache{problem, make_chebyshev_grid(64)};
  std::vector<double> p = nc::testing::granular_params(0.35, 22.846, 0.5);
  const Pencil& P = cache.class_pencil(p, Symmetry::Symmetric).pencil;
  Eigen::VectorXcd q0 = long_wave_branches(P, 2).at(0).q[0];
};

// One long-wave expansion to order 4 at a traced row (what each Newton iterate of the
// long-wave branch and each of its error-estimate and gradient rows builds).
void LongWaveSeriesBuild(benchmark::State& state) {
  LongWaveRow r;
  for (auto _ : state) benchmark::DoNotOptimize(LongWaveSeries(r.P, 4, &r.q0, 2).expansion().a2);
}
BENCHMARK(LongWaveSeriesBuild)->Unit(benchmark::kMillisecond);

// One long-wave row of a curve's gradient (figure 6's scene: nubar and the five material and
// wall parameters), from the cached base state and pencil: the row's expansion, the class
// pencil's derivatives along seven base tangents (second-order AD) and the expansion's forward
// mode along each.
void LongWaveRowGradient(benchmark::State& state) {
  LongWaveRow r;
  std::vector<int> ks = {kNubar};
  for (int k : gradient_parameters(problem)) ks.push_back(k);
  for (auto _ : state) {
    Eigen::VectorXcd q0 = r.q0;
    benchmark::DoNotOptimize(long_wave_gradient(r.cache, r.p, kWidth, Symmetry::Symmetric, ks, q0));
  }
}
BENCHMARK(LongWaveRowGradient)->Unit(benchmark::kMillisecond);

// The class pencil's derivatives alone, along the seven tangents of LongWaveRowGradient.
void ClassPencilDerivatives(benchmark::State& state) {
  LongWaveRow r;
  std::vector<int> ks = {kWidth, kNubar};
  for (int k : gradient_parameters(problem)) ks.push_back(k);
  for (auto _ : state) benchmark::DoNotOptimize(r.cache.class_pencil_derivatives(r.p, Symmetry::Symmetric, ks));
}
BENCHMARK(ClassPencilDerivatives)->Unit(benchmark::kMillisecond);

void LongWaveA2DerivativeExact(benchmark::State& state) {
  LongWaveRow r;
  for (auto _ : state) {
    const LongWaveSeries s(r.P, 4, &r.q0, 2);
    const Pencil dP = r.cache.class_pencil_derivatives(r.p, Symmetry::Symmetric, {kWidth}).at(0);
    benchmark::DoNotOptimize(s.derivative(dP, 2));
  }
}
BENCHMARK(LongWaveA2DerivativeExact)->Unit(benchmark::kMillisecond);

void LongWaveA2DerivativeOneSided(benchmark::State& state) {
  LongWaveRow r;
  for (auto _ : state) {
    const double a2 = long_wave_expansion(r.P, 4, &r.q0, 2).a2;
    const double h = 1e-7 * r.p[kWidth];
    const double a2h = long_wave_expansion(r.cache.moved_class_pencil(r.p, Symmetry::Symmetric, kWidth, h).pencil, 4, &r.q0, 2).a2;
    benchmark::DoNotOptimize((a2h - a2) / h);
  }
}
BENCHMARK(LongWaveA2DerivativeOneSided)->Unit(benchmark::kMillisecond);

// The brute-force way to one boundary point at the traced curve's accuracy: bisection on the
// dominant growth (40 K, both classes, N = 64) to 1e-4 in width at nubar = 0.15 (one run).
void BruteForceBoundaryPoint(benchmark::State& state) {
  const Grid g = make_chebyshev_grid(64);
  const auto Ks = nc::testing::geometric_K(0.01, 8, 40);
  for (auto _ : state)
    benchmark::DoNotOptimize(critical_by_bisection(problem, g, kPointA, kWidth, 20, 40, Ks, 1e-4));
}
BENCHMARK(BruteForceBoundaryPoint)->Iterations(1)->Unit(benchmark::kSecond);

// The error estimates of a dominant mode (maximum_errors, the dispersion scene's
// dominant.json) at point B, e_w 0.5, Chebyshev N = range(0), beside one modes() call at its K
// (a dense spectrum and its checks; the scan before it makes one per K and class): counter
// `per_spectrum`.
void DominantModeErrors(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const StabilityPoint pt(problem, make_chebyshev_grid(N), nc::testing::granular_params(0.40, 33.3, 0.5), true);
  const Mode m = dominant_mode(pt.dispersion(), nc::testing::geometric_K(0.1, 6, 16)).mode;
  const std::clock_t c0 = std::clock();
  benchmark::DoNotOptimize(pt.dispersion().modes(m.K, m.symmetry, 1));
  const double spectrum_cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  double cpu = 0;
  for (auto _ : state) {
    const std::clock_t t0 = std::clock();
    benchmark::DoNotOptimize(maximum_errors(pt.dispersion(), m));
    cpu += double(std::clock() - t0) / CLOCKS_PER_SEC;
  }
  state.counters["cpu_ms"] = 1e3 * cpu / state.iterations();
  state.counters["per_spectrum"] = cpu / state.iterations() / spectrum_cpu;
}
BENCHMARK(DominantModeErrors)->Arg(48)->Arg(96)->Unit(benchmark::kMillisecond);
}  // namespace

// BENCHMARK_MAIN with the tool's allocator settings (what neutral_curve runs with).
int main(int argc, char** argv) {
  nc::keep_freed_memory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
