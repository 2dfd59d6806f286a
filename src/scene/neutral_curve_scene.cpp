// Scene neutral_curve: the stability boundary traced directly by bordered continuation, with
// branch switches (figure 6 of Wang, Jackson & Sundaresan 1997).
#include <chrono>
#include <cmath>
#include <ctime>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "boundary_movement.hpp"
#include "kinds.hpp"
#include "trace_output.hpp"
#include "traced_boundary.hpp"
#include "neutral/base/base_state.hpp"
#include "neutral/core/work_counters.hpp"
#include "neutral/neutral/boundary_gradient.hpp"
#include "neutral/neutral/neutral_curve.hpp"
#include "neutral/neutral/neutral_errors.hpp"
#include "neutral/neutral/row_estimator.hpp"

namespace nc {
namespace {

// The rows at the values of neutral.at: the trace lands on each (TraceOptions::at), so each is
// a row of its own, solved there. Listed in summary.json; a value the trace did not reach (the
// boundary enters the window later, or the trace stopped before it) is listed with no row.
nlohmann::json at_rows(const TraceOptions& o, const std::string& a, const std::string& m, const std::string& kn,
                       const NeutralCurve& curve) {
  nlohmann::json out = nlohmann::json::array();
  for (double v : o.at) {
    const CurvePoint* hit = nullptr;
    for (const auto& pt : curve.points)
      if (std::abs(pt.along - v) <= 1e-12 * std::max(1.0, std::abs(v))) hit = &pt;
    if (hit)
      out.push_back({{a, hit->along}, {m, hit->mu}, {kn, hit->K}, {"symmetry", std::string(1, symmetry_code(hit->symmetry))},
                     {"onset", hit->long_wave ? "long-wave" : "finite-K"}, {"row", hit - curve.points.data()}});
    else
      out.push_back({{a, v}, {m, nullptr}, {"why", "not reached by the trace"}});
  }
  return out;
}

// plot.sensitivity: the boundary at p_k -+ delta to first order, mu -+ delta dmu/dp_k, each row;
// the problem's derived columns at both.
struct Band {
  int parameter = -1;  // index into gparams
  double delta = 0;
  std::string header;
  std::ostringstream rows;
};

int trace_and_write(const SceneInput& in, const OutputDir& out, std::ostream& log, const std::vector<int>& gparams,
                    const CurveTables& tables, TraceRecorder& recorder);

// A failure after the trace published rows (its estimates, the plot) leaves them saying so.
int run_neutral_curve(const SceneInput& in, const OutputDir& out, std::ostream& log) {
  const TraceOptions o = read_trace_options(in);
  const TracePlane plane = trace_plane(*in.problem, o);
  // The boundary's gradient in every material and wall parameter (boundary_gradient.hpp), and
  // in `along` (the curve's own slope, which a switch's movement needs): appended columns.
  std::vector<int> gparams = {plane.along};
  for (int k : gradient_parameters(*in.problem))
    if (k != plane.along && k != plane.mu) gparams.push_back(k);  // a material `along` is there already
  const CurveTables tables(in, o, gparams);
  TraceRecorder recorder(in, o, tables, out, log);
  try {
    return trace_and_write(in, out, log, gparams, tables, recorder);
  } catch (const std::exception& e) {
    recorder.fail_published(e.what());
    throw;
  }
}

// The cases traced one after another, their files published as they go (TraceRecorder).
int trace_and_write(const SceneInput& in, const OutputDir& out, std::ostream& log, const std::vector<int>& gparams,
                    const CurveTables& tables, TraceRecorder& recorder) {
  TraceOptions o = read_trace_options(in);
  o.progress = [&log](const std::string& line) { log << line << std::endl; };
  const auto params = in.problem->parameters();
  const TracePlane plane = trace_plane(*in.problem, o);
  const std::string a = o.along, m = o.solve_for;

  Band band;
  if (const auto bp = in.file.find("plot.sensitivity.parameter")) {
    for (size_t j = 1; j < gparams.size(); ++j)
      if (params[gparams[j]].name == bp->Scalar()) band.parameter = static_cast<int>(j);
    band.delta = in.file.number("plot.sensitivity.delta");
    std::ostringstream h;
    for (const auto& v : in.varying_names) h << v << ",";
    h << a << "," << m << "," << m << "_minus," << m << "_plus";
    for (const auto& d : tables.derived(in.cases.front(), o.from, 1.0)) h << "," << d.first << "_minus," << d.first << "_plus";
    band.header = h.str() + "\n";
  }
  double largest_error = 0;
  double trace_seconds = 0, gradient_seconds = 0, after_seconds = 0;
  for (const auto& c : in.cases) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string where = c.varying.empty() ? "" : " at " + c.label();
    // discretization.tolerance: the whole curve traced again at a higher N until its estimates
    // meet it (traced_boundary.hpp), published when it does; without one, published as it goes.
    const bool to_tolerance = read_tolerance(in) > 0;
    TracedBoundary traced;
    // Without a tolerance the rows' gradients and estimates are computed beside the trace, on
    // the core it leaves idle (row_estimator.hpp).
    std::unique_ptr<RowEstimator> estimator;
    double beside_cpu = 0;
    const std::clock_t cpu0 = std::clock();
    if (to_tolerance) {
      traced = trace_to_tolerance(in, c.p, o, c.varying.empty() ? "" : c.label(), log, true);
    } else {
      traced.grid = in.grid.make();
      estimator = std::make_unique<RowEstimator>(*in.problem, traced.grid, c.p, o, gparams);
      auto record = recorder.recorder(c);
      o.on_update = [&record, &estimator](const NeutralCurve& cv, TraceEvent e) {
        record(cv, e);
        estimator->update(cv, e);
      };
      traced.curve = trace_neutral_curve(*in.problem, traced.grid, c.p, o);
      o.on_update = nullptr;
      beside_cpu = estimator->cpu_so_far();
    }
    const double trace_cpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC - beside_cpu;
    const Grid& grid = traced.grid;
    const NeutralCurve& curve = traced.curve;
    if (!curve.complete) {
      // The traced part is kept, with its estimates where they can be had.
      log << "neutral curve" << where << " stopped after " << curve.points.size() << " rows: " << curve.message << "\n";
      if (curve.points.empty()) {
        recorder.publish_failure(c, curve, nullptr, nullptr);
      } else {
        try {
          const RowEstimator::Result r =
              estimator ? estimator->finish(curve)
                        : RowEstimator::Result{curve_gradients(*in.problem, grid, c.p, plane.along, plane.mu, curve, gparams),
                                               estimate_curve_errors(*in.problem, grid, c.p, o, curve)};
          recorder.publish_failure(c, curve, &r.errors, &r.gradients);
        } catch (const std::exception& e) {
          log << "  the traced part without its estimates: " << e.what() << "\n";
          recorder.publish_failure(c, curve, nullptr, nullptr, e.what());
        }
      }
      throw SolveError("neutral curve" + where + ": " + curve.message);
    }
    log << "  traced: " << curve.points.size() << " rows, " << curve.switches.size()
        << " switches; their gradients and error estimates next" << std::endl;
    const auto t1 = std::chrono::steady_clock::now();
    std::vector<BoundaryGradient> grads;
    // Every row and switch re-converged on the check grid (issue 10): relative errors of mu.
    CurveErrors err;
    if (estimator) {
      RowEstimator::Result r = estimator->finish(curve);
      grads = std::move(r.gradients);
      err = std::move(r.errors);
      // CPU against CPU: the gradients ran beside the trace, so their wall time says nothing.
      trace_seconds += trace_cpu;
      gradient_seconds += r.gradient_cpu;
      after_seconds += r.wait;
    } else {
      grads = curve_gradients(*in.problem, grid, c.p, plane.along, plane.mu, curve, gparams);
      const auto t2 = std::chrono::steady_clock::now();
      trace_seconds += std::chrono::duration<double>(t1 - t0).count() - traced.errors.seconds;
      gradient_seconds += std::chrono::duration<double>(t2 - t1).count();
      err = traced.errors;
    }
    if (band.parameter > 0)
      for (size_t i = 0; i < curve.points.size(); ++i) {
        const CurvePoint& pt = curve.points[i];
        const double shift = band.delta * grads[i].dmu_dp[band.parameter];
        for (const auto& v : c.varying) band.rows << num(v.second) << ",";
        band.rows << num(pt.along) << "," << num(pt.mu) << "," << num(pt.mu - shift) << "," << num(pt.mu + shift);
        const auto lo = tables.derived(c, pt.along, pt.mu - shift), hi = tables.derived(c, pt.along, pt.mu + shift);
        for (size_t k = 0; k < lo.size(); ++k) band.rows << "," << num(lo[k].second) << "," << num(hi[k].second);
        band.rows << "\n";
      }
    nlohmann::json j;
    for (const auto& v : c.varying) j[v.first] = v.second;
    j["points"] = curve.points.size();
    j["switches"] = curve.switches.size();
    j["N"] = grid.N;
    if (read_tolerance(in) > 0) j["tolerance"] = read_tolerance(in);
    j["safety_checks"] = curve.safety_checks;
    if (!o.at.empty()) j["at"] = at_rows(o, a, m, presentation_of(*in.problem).wavenumber, curve);
    if (!curve.note.empty()) j["note"] = curve.note;
    if (!curve.warnings.empty()) j["warnings"] = curve.warnings;
    for (const auto& w : curve.warnings) log << "warning: " << w << "\n";
    const std::string name = c.varying.empty() ? std::string("neutral curve") : c.label();
    if (curve.points.empty()) {
      // Stable in the whole window: a result, not a failure.
      j["most_stable"] = nullptr;
      j["error"] = 0.0;  // nothing reported that could carry one
      recorder.add_complete("", "", j);
      log << name << ": no points: " << curve.note << "\n";
      continue;
    }
    // The most stable point: the largest critical value of `solve_for` along the curve.
    const CurvePoint* top = &curve.points.front();
    for (const auto& pt : curve.points)
      if (pt.mu > top->mu) top = &pt;
    j["most_stable"] = {{a, top->along}, {m, top->mu}, {presentation_of(*in.problem).wavenumber, top->K}, {"error", err.rows[top - &curve.points.front()]}};
    j["error"] = err.largest;
    j["N_check"] = err.check_N;
    j["error_seconds"] = err.seconds;
    largest_error = std::max(largest_error, err.largest);
    recorder.add_complete(tables.curve_rows(c, curve, &err, &grads), tables.switch_rows(c, curve, &err, &grads), j);
    log << name << ": " << curve.points.size() << " points, " << curve.switches.size() << " branch switches, largest critical "
        << m << " = " << std::setprecision(5) << top->mu << " at " << a << " = " << top->along << " (relative error <= "
        << std::setprecision(2) << err.largest << " on " << grid.describe() << ", from its check grid N = " << err.check_N
        << " in " << std::setprecision(3) << err.seconds << " s)\n";
  }
  const WorkCounters& w = work_counters();
  // discretization.tolerance: no estimator, wall times, the gradients after the trace.
  if (read_tolerance(in) > 0)
    log << "boundary gradient in " << gparams.size() - 1 << " parameters: " << std::setprecision(3) << gradient_seconds
        << " s on top of " << trace_seconds << " s of tracing (" << 100 * gradient_seconds / trace_seconds << "%)\n";
  else
    log << "boundary gradient in " << gparams.size() - 1 << " parameters: " << std::setprecision(3) << gradient_seconds
        << " s of CPU beside " << trace_seconds << " s of the trace's own (" << 100 * gradient_seconds / trace_seconds
        << "%); gradients and error estimates finished " << after_seconds << " s after the trace\n";
  nlohmann::json summary = recorder.summary("complete");
  summary["work"] = {{"base_solves", w.base_solves.load()}, {"base_jacobians", w.base_jacobians.load()},
                     {"linearizations", w.linearizations.load()}, {"bordered_lus", w.bordered_lus.load()},
                     {"dense_spectra", w.dense_spectra.load()}, {"shift_inverts", w.shift_inverts.load()}};
  summary["error"] = largest_error;
  if (band.parameter > 0) {
    out.write("sensitivity_band.csv", band.header + band.rows.str());
    summary["sensitivity_band"] = {{"parameter", params[gparams[band.parameter]].name}, {"delta", band.delta},
                                   {"file", "sensitivity_band.csv"}};
  }
  out.write("neutral_curve.csv", recorder.curve_csv());
  out.write("switches.csv", recorder.switch_csv());
  out.write_json("summary.json", summary);
  bool any_points = false;
  for (const auto& [name, v] : summary["cases"].items()) any_points = any_points || v["points"].get<size_t>() > 0;
  if (in.plot && !any_points) log << "no plot: no boundary in the window\n";
  if (in.plot && any_points) {
    const int lead = static_cast<int>(in.varying_names.size());
    const bool has_derived = !derived_values(*in.problem, in.cases[0].p.data()).empty();
    const int ycol = lead + (has_derived ? 3 : 2);
    std::ostringstream g;
    g << "set terminal pngcairo noenhanced size 800,560 font 'Sans,10'\nset output OUT\nset datafile separator ','\n"
      << "set grid\nset key top right\nset xlabel '" << a << "'\nset ylabel '"
      << (has_derived ? derived_values(*in.problem, in.cases[0].p.data())[0].first : m) << "'\n"
      << "set title 'neutral stability curve (traced by bordered continuation): "
      << (has_derived ? "stable above, unstable below" : "stable below, unstable above") << "'\n"
      << "set label 'stable' at graph 0.45, graph 0.93 font 'Sans,14'\nset label 'unstable' at graph 0.03, graph 0.05 font 'Sans,14'\n";
    const int sym = lead + (has_derived ? 7 : 6), onset = sym + 2;
    auto series = [&](const std::string& cls, const std::string& kind, const std::string& style, const std::string& title) {
      return "'neutral_curve.csv' every ::1 using " + std::to_string(lead + 1) + ":((strcol(" + std::to_string(sym) +
             ") eq '" + cls + "' && strcol(" + std::to_string(onset) + ") eq '" + kind + "') ? $" + std::to_string(ycol) +
             " : NaN) with linespoints " + style + " title '" + title + "'";
    };
    g << "plot ";
    if (band.parameter > 0) {
      // Behind the curve: the first-order band of plot.sensitivity, in the plotted quantity.
      const int lo = lead + (has_derived ? 5 : 3);
      std::ostringstream t;
      t << params[gparams[band.parameter]].name << " +- " << band.delta << " (first order)";
      g << "'sensitivity_band.csv' every ::1 using " << lead + 1 << ":" << lo << ":" << lo + 1
        << " with filledcurves fs transparent solid 0.3 noborder lc rgb 'orange' title '" << t.str() << "', ";
    }
    g << series("S", "finite-K", "pt 7 ps 0.5 lw 2 lc rgb 'black'", "SDW (symmetric), finite K") << ", "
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

std::vector<KeySpec> neutral_curve_keys(const PdeProblem& problem) {
  std::vector<KeySpec> keys = neutral_trace_keys(problem);
  KeySpec par{"plot.sensitivity.parameter", KeyType::String};
  for (int k : gradient_parameters(problem)) par.choices.push_back(problem.parameters()[k].name);
  par.choice_noun = "a material or wall parameter of problem " + problem.name();
  par.default_text = "(none: no band)";
  par.help = "draw the band the boundary moves to, to first order, when this parameter changes by -+ delta: "
             "solve_for -+ delta d<solve_for>/d<parameter> from the gradient columns, each row (sensitivity_band.csv)";
  keys.push_back(par);
  keys.push_back(positive_key("plot.sensitivity.delta", "0.01", "the change of plot.sensitivity.parameter the band shows"));
  return keys;
}

void check_neutral_curve(const SceneInput& in) {
  check_trace_keys(in);
  if (in.file.find("plot.sensitivity.delta") && !in.file.find("plot.sensitivity.parameter"))
    in.file.fail("plot.sensitivity.delta", "'plot.sensitivity.delta' needs 'plot.sensitivity.parameter' (the parameter whose band to draw)");
}

}  // namespace

SceneKind neutral_curve_scene() {
  return {"neutral_curve",
          "the stability boundary traced by bordered continuation with branch switches (neutral_curve.csv, "
          "switches.csv, summary.json, neutral_curve.png); figure 6",
          neutral_curve_keys, check_neutral_curve, run_neutral_curve, nullptr, [](const PdeProblem& p) {
            const std::string why = needs_parameters(p, 2, "a boundary traced in one parameter while solving for another");
            return why.empty() ? why : why + "; scene wavenumber_curve traces the neutral curve in (" + presentation_of(p).wavenumber + ", a parameter)";
          }};
}

}  // namespace nc
