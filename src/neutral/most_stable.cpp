#include "neutral/neutral/most_stable.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <future>
#include <tuple>

#include "neutral/core/parabola.hpp"
#include "neutral/core/parallel_cases.hpp"
#include "neutral/neutral/brute_force.hpp"
#include "neutral/neutral/neutral_errors.hpp"

namespace nc {

Extreme most_stable(const NeutralCurve& c) {
  Extreme e;
  if (c.points.empty()) return e;
  size_t k = 0;
  for (size_t i = 1; i < c.points.size(); ++i)
    if (c.points[i].mu > c.points[k].mu) k = i;
  const CurvePoint& top = c.points[k];
  e = {true, top.along, top.mu, top.K, top.symmetry, "smooth", static_cast<int>(k), -1};
  for (size_t s = 0; s < c.switches.size(); ++s)
    if (std::abs(c.switches[s].along - top.along) < 1e-9) e.kind = "switch", e.switch_index = static_cast<int>(s);
  if (e.kind == "switch") return e;  // s.mu is the new branch's width there
  if (k == 0 || k + 1 == c.points.size()) {
    e.kind = "edge";
    return e;
  }
  const CurvePoint &a = c.points[k - 1], &b = c.points[k + 1];
  if (a.branch != top.branch || b.branch != top.branch) return e;  // a kink the switch list missed: keep the point
  std::tie(e.along, e.mu) = parabola_vertex(a.along, top.along, b.along, a.mu, top.mu, b.mu);
  return e;
}

double growth_at_mu_max(const PdeProblem& problem, const Grid& grid, std::vector<double> p, const TraceOptions& o) {
  const TracePlane plane = trace_plane(problem, o);
  // The three points are independent: the first on a second thread unless --threads 1 (the
  // last case of a sensitivity run, it would otherwise leave the other core idle once the
  // reference curve is done; the maximum is the same either way).
  auto at = [&, p](double t) mutable {
    p[plane.along] = o.from + t * (o.to - o.from);
    p[plane.mu] = o.mu_max;
    return dominant_growth(problem, grid, p, o.K_grid).mode.growth();
  };
  std::future<double> first = std::async(case_threads() > 1 ? std::launch::async : std::launch::deferred, at, 0.0);
  double rest = -HUGE_VAL;
  std::exception_ptr failed;
  try {
    rest = std::max(at(0.5), at(1.0));
  } catch (...) {
    failed = std::current_exception();
  }
  const double g = std::max(first.get(), rest);  // the first point's failure first, as serially
  if (failed) std::rethrow_exception(failed);
  return g;
}

std::vector<MostStableStep> continue_most_stable(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p0,
                                                 int parameter, double lo, double hi, int steps, double near,
                                                 double window, const TraceOptions& options) {
  std::vector<MostStableStep> out;
  double centre = near;
  const int n_values = hi > lo ? steps : 1;
  for (int k = 0; k < n_values; ++k) {
    MostStableStep step;
    step.value = n_values == 1 ? lo : lo + (hi - lo) * k / (n_values - 1);
    std::vector<double> p = p0;
    p[parameter] = step.value;
    TraceOptions o = options;
    Extreme& e = step.point;
    // Move the window until the maximum is inside it (at most four moves).
    for (int move = 0; move < 5; ++move) {
      o.from = std::max(centre - window, 1e-3);
      o.to = centre + window;
      o.chunk = window;
      const NeutralCurve c = trace_neutral_curve(problem, grid, p, o);
      if (c.points.empty()) break;
      e = most_stable(c);
      step.error = estimate_curve_errors(problem, grid, p, o, c).largest;
      if (!c.complete) {
        // Traced part-way: the maximum counts only if the curve went on past it.
        step.stopped = c.message;
        if (e.kind == "edge" || std::abs(e.along - c.points.back().along) < 1e-12) {
          e.found = false;
          break;
        }
      }
      centre = e.along;
      if (e.kind != "edge") break;
    }
    if (e.found) {
      step.status = "found";
    } else if (!step.stopped.empty()) {
      step.status = "stopped";
    } else {
      step.growth_at_mu_max = growth_at_mu_max(problem, grid, p, o);
      step.status = step.growth_at_mu_max < 0 ? "stable" : "unstable";
    }
    out.push_back(step);
    if (step.status == "unstable") break;
  }
  return out;
}

}  // namespace nc
