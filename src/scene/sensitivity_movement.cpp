#include "sensitivity_movement.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "boundary_movement.hpp"
#include "neutral/neutral/boundary_gradient.hpp"
#include "traced_boundary.hpp"

namespace nc {
namespace {

// The curve's rows `rows` only, with its switches (boundary_movement reads nothing else).
NeutralCurve rows_of(const NeutralCurve& c, const std::vector<int>& rows) {
  NeutralCurve sub = c;
  sub.points.clear();
  for (int i : rows) sub.points.push_back(c.points[i]);
  return sub;
}

}  // namespace

nlohmann::json sensitivity_movement(const SceneInput& in, const std::vector<double>& p, TraceOptions o, double delta,
                                    const std::map<std::string, std::vector<double>>& values, std::ostream& log) {
  const PdeProblem& problem = *in.problem;
  const auto params = problem.parameters();
  const TracePlane plane = trace_plane(problem, o);
  const std::string a = o.along, m = o.solve_for;
  const auto t0 = std::chrono::steady_clock::now();
  log << "reference curve at the scene's values:" << std::endl;
  o.progress = [&log](const std::string& line) { log << line << std::endl; };
  const TracedBoundary traced = trace_to_tolerance(in, p, o, "the reference curve", log);
  const NeutralCurve& c = traced.curve;
  if (!c.complete) throw SolveError("sensitivity, the reference curve: " + c.message);
  std::vector<int> gparams = {plane.along};
  for (int k : gradient_parameters(problem)) gparams.push_back(k);
  auto derived = [&](std::vector<double> q, double along, double mu) {
    q[plane.along] = along;
    q[plane.mu] = mu;
    return derived_values(problem, q.data());
  };
  const std::string dname = derived(p, o.from, 1.0).empty() ? "" : derived(p, o.from, 1.0)[0].first;
  // The problem's first derived column (granular flow: d_over_delta), where it has one.
  auto derived_cell = [&](const std::vector<double>& q, double along, double mu) {
    return dname.empty() ? std::string() : "," + num(derived(q, along, mu)[0].second);
  };
  const std::string dcol = dname.empty() ? "" : "," + dname, kn = presentation_of(problem).wavenumber;

  std::ostringstream mv, pr;
  mv << "point,kind," << a << "," << m << (dname.empty() ? "" : "," + dname) << ",error,along_error,parameter,d" << a
     << "_dp,d" << m << "_dp,gradient_error,delta," << a << "_shift," << m << "_shift," << m << "_shift_relative\n";
  // As families.csv: the problem's derived column after the two parameters.
  pr << "parameter,value," << a << "," << m << dcol << "\n";
  std::ostringstream ref;
  ref << a << "," << m << dcol << "," << kn << ",symmetry,branch,onset,error," << kn << "_error";
  for (size_t k = 1; k < gparams.size(); ++k) ref << ",d" << m << "_d" << params[gparams[k]].name;
  ref << "\n";
  nlohmann::json j;
  j["reference"] = {{"points", c.points.size()}, {"switches", c.switches.size()}, {"N", traced.grid.N},
                    {"error", traced.errors.largest}};
  j["movement"] = nlohmann::json::array();
  j["error"] = traced.errors.largest;
  if (!c.warnings.empty()) j["reference"]["warnings"] = c.warnings;
  for (const auto& w : c.warnings) log << "warning: " << w << "\n";
  if (c.points.empty()) {
    j["reference"]["note"] = c.note;
    log << "  no boundary in the window: " << c.note << "\n";
    j["files"] = {{"movement.csv", mv.str()}, {"prediction.csv", pr.str()}, {"reference.csv", ref.str()}};
    return j;
  }
  const auto t1 = std::chrono::steady_clock::now();
  const std::vector<BoundaryGradient> grads = curve_gradients(problem, traced.grid, p, plane.along, plane.mu, c, gparams);
  for (size_t r = 0; r < c.points.size(); ++r) {
    const CurvePoint& pt = c.points[r];
    ref << num(pt.along) << "," << num(pt.mu) << derived_cell(p, pt.along, pt.mu) << "," << num(pt.K) << ","
        << symmetry_code(pt.symmetry) << "," << pt.branch << "," << (pt.long_wave ? "long-wave" : "finite-K") << ","
        << num(traced.errors.rows[r]) << "," << num(traced.errors.rows_K[r]);
    for (size_t k = 1; k < gparams.size(); ++k) ref << "," << num(grads[r].dmu_dp[k]);
    ref << "\n";
  }
  const std::vector<PointMovement> moves = boundary_movement(c, grads);
  // The same movement from the gradients on the check grid at the rows it reads: its error.
  const std::vector<int> rows = movement_rows(c);
  const NeutralCurve sub = rows_of(c, rows);
  const std::vector<PointMovement> checked =
      boundary_movement(sub, curve_gradients(problem, check_grid(traced.grid), p, plane.along, plane.mu, sub, gparams));
  if (checked.size() != moves.size()) throw std::logic_error("sensitivity: the check grid's movement has other points");
  const auto t2 = std::chrono::steady_clock::now();

  // The point's own error: its switch's, or its row's.
  auto point_errors = [&](const PointMovement& pm) -> std::pair<double, double> {
    for (size_t k = 0; k < c.switches.size(); ++k)
      if (c.switches[k].along == pm.along && pm.kind == "switch")
        return {traced.errors.switches[k], traced.errors.switches_along[k]};
    const Extreme e = most_stable(c);
    return {traced.errors.rows[e.row], 0.0};
  };
  double largest = traced.errors.largest;
  for (size_t i = 0; i < moves.size(); ++i) {
    const PointMovement& pm = moves[i];
    const auto [err, along_err] = point_errors(pm);
    nlohmann::json e{{"point", pm.point}, {"kind", pm.kind}, {a, pm.along}, {m, pm.mu}, {"error", err}, {"along_error", along_err}};
    log << "  " << pm.point << " (" << pm.kind << ") at " << a << " = " << std::setprecision(7) << pm.along << ", " << m
        << " = " << pm.mu << ":";
    if (!pm.has_gradient || !checked[i].has_gradient) log << " no gradient (the tracer wrote one branch's row only)";
    for (size_t k = 1; k < gparams.size(); ++k) {
      const std::string pn = params[gparams[k]].name;
      mv << pm.point << "," << pm.kind << "," << num(pm.along) << "," << num(pm.mu);
      if (!dname.empty()) mv << "," << num(derived(p, pm.along, pm.mu)[0].second);
      mv << "," << num(err) << "," << num(along_err) << "," << pn;
      if (!pm.has_gradient || !checked[i].has_gradient) {
        mv << ",,,,,,,\n";
        continue;
      }
      const double da = pm.dalong_dp[k - 1], dm = pm.dmu_dp[k - 1];
      // Relative to the larger of the derivative and the value itself: a derivative that
      // vanishes (along at an edge, or e_w's on a branch that hardly feels it) has no relative
      // error of its own.
      const double ge = std::max(check_error(traced.grid, da, checked[i].dalong_dp[k - 1], std::abs(pm.along)),
                                 check_error(traced.grid, dm, checked[i].dmu_dp[k - 1], std::abs(pm.mu)));
      largest = std::max(largest, ge);
      mv << "," << num(da) << "," << num(dm) << "," << num(ge) << "," << num(delta) << "," << num(da * delta) << ","
         << num(dm * delta) << "," << num(dm * delta / pm.mu) << "\n";
      e[pn] = {{"d" + a + "_dp", da}, {"d" + m + "_dp", dm}, {"gradient_error", ge}, {a + "_shift", da * delta},
               {m + "_shift", dm * delta}};
      log << " per " << delta << " of " << pn << ": " << std::setprecision(3) << da * delta << " in " << a << ", "
          << dm * delta << " in " << m << ";";
    }
    log << "\n";
    j["movement"].push_back(e);
  }
  j["movement_delta"] = delta;

  // Each listed value's first-order prediction from the reference curve.
  for (const auto& [coef, list] : values) {
    int g = -1;
    for (size_t k = 1; k < gparams.size(); ++k)
      if (params[gparams[k]].name == coef) g = static_cast<int>(k);
    if (g < 0) continue;
    const double v0 = p[gparams[g]];
    for (double v : list) {
      std::vector<double> q = p;
      q[gparams[g]] = v;
      for (size_t r = 0; r < c.points.size(); ++r) {
        const double mu = c.points[r].mu + (v - v0) * grads[r].dmu_dp[g];
        pr << coef << "," << num(v) << "," << num(c.points[r].along) << "," << num(mu) << derived_cell(q, c.points[r].along, mu)
           << "\n";
      }
    }
  }
  const double trace_s = std::chrono::duration<double>(t1 - t0).count(), grad_s = std::chrono::duration<double>(t2 - t1).count();
  j["reference"]["trace_seconds"] = trace_s;
  j["reference"]["gradient_seconds"] = grad_s;
  j["error"] = largest;
  log << "  reference curve: " << c.points.size() << " rows on " << traced.grid.describe() << " in " << std::setprecision(3)
      << trace_s << " s (with its error estimates), gradients and their check in " << grad_s << " s\n";
  j["files"] = {{"movement.csv", mv.str()}, {"prediction.csv", pr.str()}, {"reference.csv", ref.str()}};
  return j;
}

}  // namespace nc
