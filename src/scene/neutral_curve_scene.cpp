// Scene neutral_curve: the stability boundary traced directly by bordered continuation, with
// branch switches (figure 6 of Wang, Jackson & Sundaresan 1997).
#include <chrono>
#include <iomanip>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "boundary_movement.hpp"
#include "kinds.hpp"
#include "traced_boundary.hpp"
#include "neutral/base/base_state.hpp"
#include "neutral/core/work_counters.hpp"
#include "neutral/neutral/boundary_gradient.hpp"
#include "neutral/neutral/neutral_curve.hpp"
#include "neutral/neutral/neutral_errors.hpp"

namespace nc {
namespace {

int run_neutral_curve(const SceneInput& in, const OutputDir& out, std::ostream& log) {
  TraceOptions o = read_trace_options(in);
  o.progress = [&log](const std::string& line) { log << line << std::endl; };
  const auto params = in.problem->parameters();
  const std::string a = params[o.along].name, m = params[o.mu].name;

  std::ostringstream csv, sw;
  nlohmann::json summary;
  summary["cases"] = nlohmann::json::array();
  bool header = false;
  double largest_error = 0;
  // The boundary's gradient in every material and wall parameter (boundary_gradient.hpp), and
  // in `along` (the curve's own slope, which a switch's movement needs): appended columns.
  std::vector<int> gparams = {o.along};
  for (int k : gradient_parameters(*in.problem)) gparams.push_back(k);
  auto dname = [&](const std::string& of, int k) { return "d" + of + "_d" + params[k].name; };
  double trace_seconds = 0, gradient_seconds = 0;
  for (const auto& c : in.cases) {
    const auto t0 = std::chrono::steady_clock::now();
    // Every row and switch re-converged on the check grid (issue 10): relative errors of mu;
    // N raised until they meet discretization.tolerance, if one is set.
    const TracedBoundary traced = trace_to_tolerance(in, c.p, o, c.varying.empty() ? "" : c.label(), log);
    const Grid& grid = traced.grid;
    const NeutralCurve& curve = traced.curve;
    const CurveErrors& err = traced.errors;
    if (!curve.complete) throw SolveError("neutral curve" + (c.varying.empty() ? "" : " at " + c.label()) + ": " + curve.message);
    const auto t1 = std::chrono::steady_clock::now();
    const std::vector<BoundaryGradient> grads = curve_gradients(*in.problem, grid, c.p, o.along, o.mu, curve, gparams);
    const auto t2 = std::chrono::steady_clock::now();
    trace_seconds += std::chrono::duration<double>(t1 - t0).count() - err.seconds;
    gradient_seconds += std::chrono::duration<double>(t2 - t1).count();
    auto derived = [&](double along, double mu) {
      std::vector<double> p = c.p;
      p[o.along] = along;
      p[o.mu] = mu;
      return in.problem->derived_columns(p.data());
    };
    if (!header) {
      for (const auto& v : in.varying_names) csv << v << ",", sw << v << ",";
      csv << a << "," << m;
      sw << a << "," << m;
      for (const auto& d : derived(o.from, 1.0)) csv << "," << d.first, sw << "," << d.first;
      csv << ",K,frequency,speed,symmetry,branch,onset,error,K_error";
      for (size_t j = 1; j < gparams.size(); ++j) csv << "," << dname(m, gparams[j]);
      csv << "," << dname(m, o.along) << "\n";
      sw << ",from_branch,to_branch,from_symmetry,to_symmetry,K_from,K_to,error,along_error";
      for (size_t j = 1; j < gparams.size(); ++j) sw << "," << dname(a, gparams[j]) << "," << dname(m, gparams[j]);
      sw << "\n";
      header = true;
    }
    for (size_t i = 0; i < curve.points.size(); ++i) {
      const CurvePoint& pt = curve.points[i];
      for (const auto& v : c.varying) csv << num(v.second) << ",";
      csv << num(pt.along) << "," << num(pt.mu);
      for (const auto& d : derived(pt.along, pt.mu)) csv << "," << num(d.second);
      csv << "," << num(pt.K) << "," << num(pt.omega) << "," << num(pt.speed) << "," << symmetry_code(pt.symmetry)
          << "," << pt.branch << "," << (pt.long_wave ? "long-wave" : "finite-K") << "," << num(err.rows[i]) << ","
          << num(err.rows_K[i]);
      for (size_t j = 1; j < gparams.size(); ++j) csv << "," << num(grads[i].dmu_dp[j]);
      csv << "," << num(grads[i].dmu_dp[0]) << "\n";
    }
    // A switch's movement from the rows of both branches at it; where the tracer wrote no row
    // of one (e.g. the source wall at nubar 0.109, switch_row) the cells stay empty.
    for (size_t k = 0; k < curve.switches.size(); ++k) {
      const BranchSwitch& s = curve.switches[k];
      const int rf = switch_row(curve, s, s.from_branch), rt = switch_row(curve, s, s.to_branch);
      SwitchGradient sg;
      if (rf >= 0 && rt >= 0) sg = switch_gradient(grads[rf], grads[rt]);
      for (const auto& v : c.varying) sw << num(v.second) << ",";
      sw << num(s.along) << "," << num(s.mu);
      for (const auto& d : derived(s.along, s.mu)) sw << "," << num(d.second);
      sw << "," << s.from_branch << "," << s.to_branch << "," << symmetry_code(s.from_symmetry) << ","
         << symmetry_code(s.to_symmetry) << "," << num(s.K_from) << "," << num(s.K_to) << "," << num(err.switches[k]) << ","
         << num(err.switches_along[k]);
      for (size_t j = 1; j < gparams.size(); ++j)
        if (sg.dalong_dp.empty())
          sw << ",,";
        else
          sw << "," << num(sg.dalong_dp[j - 1]) << "," << num(sg.dmu_dp[j - 1]);
      sw << "\n";
    }
    nlohmann::json j;
    for (const auto& v : c.varying) j[v.first] = v.second;
    j["points"] = curve.points.size();
    j["switches"] = curve.switches.size();
    j["N"] = grid.N;
    if (read_tolerance(in) > 0) j["tolerance"] = read_tolerance(in);
    j["safety_checks"] = curve.safety_checks;
    if (!curve.note.empty()) j["note"] = curve.note;
    const std::string name = c.varying.empty() ? std::string("neutral curve") : c.label();
    if (curve.points.empty()) {
      // Stable in the whole window: a result, not a failure.
      j["most_stable"] = nullptr;
      j["error"] = 0.0;  // nothing reported that could carry one
      summary["cases"].push_back(j);
      log << name << ": no points: " << curve.note << "\n";
      continue;
    }
    // The most stable point: the largest critical value of `solve_for` along the curve.
    const CurvePoint* top = &curve.points.front();
    for (const auto& pt : curve.points)
      if (pt.mu > top->mu) top = &pt;
    j["most_stable"] = {{a, top->along}, {m, top->mu}, {"K", top->K}, {"error", err.rows[top - &curve.points.front()]}};
    j["error"] = err.largest;
    j["N_check"] = err.check_N;
    j["error_seconds"] = err.seconds;
    largest_error = std::max(largest_error, err.largest);
    summary["cases"].push_back(j);
    log << name << ": " << curve.points.size() << " points, " << curve.switches.size() << " branch switches, largest critical "
        << m << " = " << std::setprecision(5) << top->mu << " at " << a << " = " << top->along << " (relative error <= "
        << std::setprecision(2) << err.largest << " on " << grid.describe() << ", from its check grid N = " << err.check_N
        << " in " << std::setprecision(3) << err.seconds << " s)\n";
  }
  const WorkCounters& w = work_counters();
  log << "boundary gradient in " << gparams.size() - 1 << " parameters: " << std::setprecision(3) << gradient_seconds
      << " s on top of " << trace_seconds << " s of tracing (" << 100 * gradient_seconds / trace_seconds << "%)\n";
  summary["work"] = {{"base_solves", w.base_solves.load()}, {"base_jacobians", w.base_jacobians.load()},
                     {"linearizations", w.linearizations.load()}, {"bordered_lus", w.bordered_lus.load()},
                     {"dense_spectra", w.dense_spectra.load()}};
  summary["error"] = largest_error;
  out.write("neutral_curve.csv", csv.str());
  out.write("switches.csv", sw.str());
  out.write_json("summary.json", summary);
  bool any_points = false;
  for (const auto& [name, v] : summary["cases"].items()) any_points = any_points || v["points"].get<size_t>() > 0;
  if (in.plot && !any_points) log << "no plot: no boundary in the window\n";
  if (in.plot && any_points) {
    const int lead = static_cast<int>(in.varying_names.size());
    const bool has_derived = !in.problem->derived_columns(in.cases[0].p.data()).empty();
    const int ycol = lead + (has_derived ? 3 : 2);
    std::ostringstream g;
    g << "set terminal pngcairo noenhanced size 800,560 font 'Sans,10'\nset output OUT\nset datafile separator ','\n"
      << "set grid\nset key top right\nset xlabel '" << a << "'\nset ylabel '"
      << (has_derived ? in.problem->derived_columns(in.cases[0].p.data())[0].first : m) << "'\n"
      << "set title 'neutral stability curve (traced by bordered continuation): "
      << (has_derived ? "stable above, unstable below" : "stable below, unstable above") << "'\n"
      << "set label 'stable' at graph 0.45, graph 0.93 font 'Sans,14'\nset label 'unstable' at graph 0.03, graph 0.05 font 'Sans,14'\n";
    const int sym = lead + (has_derived ? 7 : 6), onset = sym + 2;
    auto series = [&](const std::string& cls, const std::string& kind, const std::string& style, const std::string& title) {
      return "'neutral_curve.csv' every ::1 using " + std::to_string(lead + 1) + ":((strcol(" + std::to_string(sym) +
             ") eq '" + cls + "' && strcol(" + std::to_string(onset) + ") eq '" + kind + "') ? $" + std::to_string(ycol) +
             " : NaN) with linespoints " + style + " title '" + title + "'";
    };
    g << "plot " << series("S", "finite-K", "pt 7 ps 0.5 lw 2 lc rgb 'black'", "SDW (symmetric), finite K") << ", "
      << series("S", "long-wave", "pt 7 ps 0.5 lw 2 dt 2 lc rgb 'black'", "SDW, long-wave onset (K -> 0)") << ", "
      << series("A", "finite-K", "pt 5 ps 0.5 lw 3 lc rgb 'red'", "ASDW (antisymmetric)") << ", "
      << "'switches.csv' every ::1 using " << lead + 1 << ":" << ycol << " with points pt 6 ps 2 lc rgb 'blue' title 'branch switch'";
    // Error bars where the plot can show them: a relative error above 1e-3 (a pixel of 560).
    if (largest_error > 1e-3)
      g << ", 'neutral_curve.csv' every ::1 using " << lead + 1 << ":" << ycol << ":($" << ycol << " * $" << onset + 1
        << ") with yerrorbars pt 0 lc rgb 'gray40' title 'error estimate'";
    g << "\n";
    out.plot("neutral_curve.png", g.str());
  }
  return 0;
}

void check_neutral_curve(const SceneInput& in) { check_trace_keys(in); }

}  // namespace

SceneKind neutral_curve_scene() {
  return {"neutral_curve",
          "the stability boundary traced by bordered continuation with branch switches (neutral_curve.csv, "
          "switches.csv, summary.json, neutral_curve.png); figure 6",
          neutral_trace_keys, check_neutral_curve, run_neutral_curve};
}

}  // namespace nc
