#include "traced_boundary.hpp"

#include <iomanip>

#include "neutral/stability/dispersion.hpp"

namespace nc {

TracedBoundary trace_to_tolerance(const SceneInput& in, const std::vector<double>& p, const TraceOptions& o,
                                  const std::string& where, std::ostream& log, bool partial) {
  const double tolerance = read_tolerance(in);
  GridSpec spec = in.grid;
  TracedBoundary t;
  const std::vector<int> ladder = tolerance_ladder(in.grid.N, std::max(in.grid.N, kTraceNCap), tolerance);
  for (int N : ladder) {
    spec.N = N;
    t.grid = spec.make();
    t.curve = trace_neutral_curve(*in.problem, t.grid, p, o);
    t.errors = CurveErrors{};
    if (!t.curve.complete && !partial) return t;
    if (!t.curve.points.empty()) t.errors = estimate_curve_errors(*in.problem, t.grid, p, o, t.curve);
    if (!t.curve.complete) return t;
    if (tolerance == 0 || t.errors.largest <= tolerance) return t;
    if (N == ladder.back())
      throw SolveError(tolerance_not_met(in, where, t.errors.largest, N, "the largest over the curve's rows and switches"));
    log << "discretization.tolerance = " << tolerance << (where.empty() ? "" : " at " + where) << ": N = " << N
        << " reaches " << std::setprecision(2) << t.errors.largest << ", tracing again at N = " << check_resolution(N) << std::endl;
  }
  return t;
}

}  // namespace nc
