#include "neutral/base/base_sweep.hpp"

#include <algorithm>

#include "neutral/continuation/arclength.hpp"
#include "neutral/core/parabola.hpp"

namespace nc {

std::vector<SweepPoint> base_sweep(const BaseSystem& system, const BaseSystem& check, std::vector<double> p,
                                   int parameter, double from, double to, double max_step) {
  p[parameter] = from;
  const BaseState start = solve_base_state(system, p);
  ArclengthOptions o;
  o.parameter = system.problem().parameters()[parameter].name;
  o.start = from;
  o.stop = to;
  o.initial_step = max_step / 4;
  o.max_step = max_step;
  o.min_step = 1e-6 * max_step;
  o.tolerance = 1e-8;
  const ArclengthResult r = continue_arclength(system, start.x, start.p, o);
  if (!r.finished) throw SolveError(r.message);
  std::vector<SweepPoint> out;
  for (const auto& pt : r.points) {
    BaseState st;
    st.x = pt.x;
    st.p = p;
    st.p[parameter] = pt.value;
    st.p = system.with_unknowns(st.x, st.p);
    out.push_back({st.p, summarize(system, st), summary_errors(system, st, check)});
  }
  return out;
}

double sweep_value(const PdeProblem& problem, const SweepPoint& pt, const std::string& name) {
  for (const auto& [n, v] : pt.summary)
    if (n == name) return v;
  return pt.p[problem.param_index(name)];
}

SweepPeak sweep_peak(const PdeProblem& problem, const std::vector<SweepPoint>& pts, const std::string& x,
                     const std::string& name) {
  auto y = [&](size_t i) { return sweep_value(problem, pts[i], name); };
  auto at = [&](size_t i) { return sweep_value(problem, pts[i], x); };
  size_t m = 0;
  for (size_t i = 1; i < pts.size(); ++i)
    if (y(i) > y(m)) m = i;
  const auto& s = pts[m].summary;
  const size_t k = std::find_if(s.begin(), s.end(), [&](const auto& v) { return v.first == name; }) - s.begin();
  SweepPeak out;
  for (size_t i = m == 0 ? 0 : m - 1; k < s.size() && i <= std::min(pts.size() - 1, m + 1); ++i)
    out.error = std::max(out.error, pts[i].errors[k]);
  if (m == 0 || m + 1 >= pts.size()) {
    out.at = at(m), out.value = y(m);
    return out;
  }
  std::tie(out.at, out.value) = parabola_vertex(at(m - 1), at(m), at(m + 1), y(m - 1), y(m), y(m + 1));
  return out;
}

}  // namespace nc
