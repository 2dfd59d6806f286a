// Scene sensitivity: how the stability boundary moves with the material and wall parameters
// (section 5 of Wang, Jackson & Sundaresan 1997: with the restitution coefficients e_p and e_w;
// the stable domain grows with e_p; at e_p = 1 the flow was stable at every width tried).
//
// 0. The answer from one curve (sensitivity.gradient, the default): the boundary traced at
//    the scene's values with its gradient in every material and wall parameter, and from it how
//    far the most stable point and each switch move per sensitivity.delta of each
//    (sensitivity_movement.hpp). Families are for changes too large for first order.
// 1. Families: a whole neutral curve (the neutral_curve scene's tracer, `neutral:` keys) for
//    each value listed under sensitivity.<parameter> (each material and wall parameter of the
//    problem may be listed), the other parameters at the scene's values.
// 2. The most stable point of the boundary (the largest critical `solve_for`, near `along` =
//    `near`) continued in each listed parameter over `steps` values spanning its list: at each
//    value the boundary is traced over a window of `along` around the previous point's, and its
//    maximum taken. A maximum at a branch switch is the codimension-2 point the tracer locates
//    by secant (exact); a smooth maximum is refined by the parabola through it and its two
//    neighbours (continue_most_stable, most_stable.hpp).
// A value at which no boundary lies below neutral.mu_max is reported as stable there, with the
// largest dominant growth found at mu_max (full spectra), never as a failure or a number.
// The reference curve, each family and each continuation are independent cases
// (parallel_cases.hpp): on the process's threads and, under mpirun, over its ranks, costliest
// first; rank 0 writes, the files those of a serial run byte for byte.
#include <algorithm>
#include <cstdint>
#include <exception>
#include <map>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "boundary_movement.hpp"
#include "case_log.hpp"
#include "kinds.hpp"
#include "trace_output.hpp"
#include "sensitivity_movement.hpp"
#include "traced_boundary.hpp"
#include "neutral/base/base_state.hpp"
#include "neutral/core/parallel_cases.hpp"
#include "neutral/neutral/boundary_gradient.hpp"
#include "neutral/neutral/most_stable.hpp"

namespace nc {
namespace {

// The parameters a sensitivity scene may vary are those a boundary's gradient is taken in, the
// material and wall parameters, in the problem's order (the order of families.csv).
std::vector<int> varied_parameters(const PdeProblem& problem) { return gradient_parameters(problem); }

std::vector<KeySpec> sensitivity_keys(const PdeProblem& problem) {
  std::vector<KeySpec> k = neutral_trace_keys(problem);
  const auto params = problem.parameters();
  for (int i : varied_parameters(problem)) {
    KeySpec v{"sensitivity." + params[i].name, KeyType::Number};
    v.list_allowed = true;
    static_cast<Range&>(v) = params[i].range;
    v.default_text = "[]";
    v.help = "values of " + params[i].name + ": one neutral curve each, and the ends of the most stable point's continuation";
    k.push_back(v);
  }
  k.push_back(positive_key("sensitivity.near", "0.3", "value of `along` near which the most stable point is sought"));
  k.push_back(positive_key("sensitivity.window", "0.04", "half-width in `along` of the local trace at each continuation step"));
  k.push_back(integer_key("sensitivity.steps", "5", 0, 200, "continuation values of the most stable point per coefficient (0: none)"));
  KeySpec g{"sensitivity.gradient", KeyType::Bool};
  g.default_text = "true";
  g.help = "trace the boundary once at the scene's values and write how far its most stable point and switches move per "
           "sensitivity.delta of each material and wall parameter, from the boundary's gradient (movement.csv), and each "
           "listed value's first-order prediction (prediction.csv, drawn beside the families)";
  k.push_back(g);
  k.push_back(positive_key("sensitivity.delta", "0.01", "the change of each parameter that movement.csv's shifts are for"));
  return k;
}

// The parameters vary under sensitivity:, so the parameters themselves must be single values.
void check_sensitivity(const SceneInput& in) {
  check_trace_keys(in);
  const auto params = in.problem->parameters();
  for (int k : varied_parameters(*in.problem)) {
    const std::string key = "sensitivity." + params[k].name;
    if (in.file.numbers(key).empty()) continue;
    if (params[k].name == in.file.string("neutral.along") || params[k].name == in.file.string("neutral.solve_for"))
      in.file.fail(key, "'" + key + "' lists the parameter the boundary is traced in; list another one");
  }
  if (in.cases.size() <= 1) return;
  for (const auto& info : params)
    if (info.name == in.varying_names.at(0))
      in.file.fail(info.yaml_path(), "a sensitivity scene takes single parameter values; list them under sensitivity:");
}

// A sensitivity scene varies a material or wall parameter besides the two of the boundary.
std::string sensitivity_not_applicable(const PdeProblem& problem) {
  const std::string why = needs_parameters(problem, 3, "a boundary in two parameters moved by a third");
  if (!why.empty() || !varied_parameters(problem).empty()) return why;
  return "it varies material or wall parameters, and the problem has none";
}

int run_sensitivity(const SceneInput& in, const OutputDir& out, std::ostream& log) {
  const auto& f = in.file;
  const TraceOptions base_options = read_trace_options(in);
  const auto params = in.problem->parameters();
  const TracePlane plane = trace_plane(*in.problem, base_options);
  const std::string a = base_options.along, m = base_options.solve_for;
  const double near = f.number("sensitivity.near"), window = f.number("sensitivity.window");
  const int steps = f.integer("sensitivity.steps");
  const Grid grid = in.grid.make();
  std::vector<double> p0 = in.cases.at(0).p;

  std::ostringstream families, sens;
  nlohmann::json summary;
  summary["families"] = nlohmann::json::array();
  summary["most_stable"] = nlohmann::json::array();
  // The problem's derived columns (granular flow: d_over_delta) after the two parameters.
  std::string derived_header;
  for (const auto& d : derived_values(*in.problem, p0.data())) derived_header += d.first + ",";
  const std::string kn = presentation_of(*in.problem).wavenumber;
  families << "parameter,value," << a << "," << m << "," << derived_header << kn << ",frequency,"
           << presentation_of(*in.problem).speed << ",symmetry,branch,onset,error\n";
  sens << "parameter,value," << a << "," << m << "," << derived_header << kn << ",symmetry,kind,error\n";
  double largest_error = 0;
  auto derived = [&](std::vector<double> p, double along, double mu) {
    p[plane.along] = along;
    p[plane.mu] = mu;
    std::string cells;
    for (const auto& d : derived_values(*in.problem, p.data())) cells += num(d.second) + ",";
    return cells;
  };
  const std::string no_derived(std::count(derived_header.begin(), derived_header.end(), ','), ',');
  auto p_at = [&](int ci, double v) {
    std::vector<double> p = p0;
    p[ci] = v;
    return p;
  };
  // The cases (parallel_cases.hpp), in the order a serial run writes them: the reference curve
  // with its gradient; then for each listed parameter a family per value, and the continuation
  // of its most stable point (one case: each step starts from the last step's point).
  const bool gradient = f.boolean("sensitivity.gradient");
  struct Task {
    enum Kind { Reference, Family, Continuation } kind;
    int ci = -1;  // the parameter varied
    double value = 0;
  };
  std::vector<Task> tasks;
  std::vector<std::string> listed;  // the parameters with values, for the plot
  if (gradient) tasks.push_back({Task::Reference});
  for (const int ci : varied_parameters(*in.problem)) {
    const std::vector<double> values = f.numbers("sensitivity." + params[ci].name);
    if (values.empty()) continue;
    listed.push_back(params[ci].name);
    for (double v : values) tasks.push_back({Task::Family, ci, v});
    if (steps > 0) tasks.push_back({Task::Continuation, ci});
  }
  // Estimated cost, for the queue's order only: the length traced in `along` plus 0.05 a trace
  // for its start; the reference a fifth more for its gradients and their check (the gradient
  // post-pass costs 11-19% of the trace, docs/performance.md).
  std::vector<double> cost;
  const double curve_cost = base_options.to - base_options.from + 0.05;
  for (const Task& t : tasks)
    cost.push_back(t.kind == Task::Reference ? 1.2 * curve_cost
                   : t.kind == Task::Family  ? curve_cost
                                             : steps * (2 * window + 0.05));

  // 0. The answer from one curve: the reference boundary's gradient.
  auto reference = [&](std::ostream& log) {
    std::map<std::string, std::vector<double>> lists;
    for (const int ci : varied_parameters(*in.problem)) lists[params[ci].name] = f.numbers("sensitivity." + params[ci].name);
    return sensitivity_movement(in, p0, base_options, f.number("sensitivity.delta"), lists, log);
  };
  // 1. A family: its rows of families.csv ("csv") and its summary entry ("entries").
  auto family = [&](int ci, double v, std::ostream& log) {
    const std::string coef = params[ci].name;
    nlohmann::json r{{"csv", ""}, {"entries", nlohmann::json::array()}, {"error", 0.0}};
    std::vector<double> p = p0;
    p[ci] = v;
    log << "family " << coef << " = " << v << ":" << std::endl;
    TraceOptions o = base_options;
    o.progress = [&log](const std::string& line) { log << line << std::endl; };
    o.on_update = trace_progress(o, log);
    // At the N that meets discretization.tolerance, if one is set (traced_boundary.hpp).
    const TracedBoundary traced = trace_to_tolerance(in, p, o, coef + " = " + num(v), log, true);
    const NeutralCurve& c = traced.curve;
    nlohmann::json j{{"parameter", coef}, {"value", v}, {"N", traced.grid.N}};
    if (c.points.empty()) {
      const double g = growth_at_mu_max(*in.problem, grid, p, o);
      if (g < 0) {
        j["stable_below_mu_max"] = true;
        j["largest_growth_at_mu_max"] = g;
        log << "  no boundary below " << m << " = " << o.mu_max << ": stable (largest dominant growth there " << g << ")\n";
        r["entries"].push_back(j);
        return r;
      }
      throw SolveError("sensitivity, " + coef + " = " + num(v) + ": " + c.message);
    }
    // A curve that stops part-way (a branch the tracer cannot follow) is kept as far as it
    // was traced, and the reason is reported with it.
    if (!c.complete) {
      j["stopped"] = c.message;
      log << "  stopped: " << c.message << "\n";
    }
    // Every row re-converged on the check grid (issue 10): relative error of mu.
    const CurveErrors& err = traced.errors;
    std::ostringstream rows;
    for (size_t k = 0; k < c.points.size(); ++k) {
      const CurvePoint& pt = c.points[k];
      rows << coef << "," << num(v) << "," << num(pt.along) << "," << num(pt.mu) << "," << derived(p, pt.along, pt.mu)
           << num(pt.K) << "," << num(pt.omega) << "," << num(pt.speed) << "," << symmetry_code(pt.symmetry) << ","
           << pt.branch << "," << (pt.long_wave ? "long-wave" : "finite-K") << "," << num(err.rows[k]) << "\n";
    }
    r["csv"] = rows.str();
    j["error"] = err.largest;
    r["error"] = err.largest;
    const Extreme e = most_stable(c);
    j["points"] = c.points.size();
    j["switches"] = c.switches.size();
    if (!c.warnings.empty()) j["warnings"] = c.warnings;
    for (const auto& w : c.warnings) log << "warning: " << w << "\n";
    j["most_stable"] = {{a, e.along}, {m, e.mu}, {"kind", e.kind}};
    r["entries"].push_back(j);
    return r;
  };
  // 2. The most stable point continued in the parameter: its rows of sensitivity.csv and its
  // entries of summary.json's most_stable.
  auto continuation = [&](int ci, std::ostream& log) {
    const std::string coef = params[ci].name;
    const std::vector<double> values = f.numbers("sensitivity." + coef);
    nlohmann::json r{{"entries", nlohmann::json::array()}};
    std::ostringstream sens;
    double largest = 0;
    const double lo = *std::min_element(values.begin(), values.end()), hi = *std::max_element(values.begin(), values.end());
    for (const MostStableStep& st : continue_most_stable(*in.problem, grid, p0, ci, lo, hi, steps, near, window, base_options)) {
      const double v = st.value;
      const Extreme& e = st.point;
      nlohmann::json j{{"parameter", coef}, {"value", v}};
      if (!st.stopped.empty()) j["stopped"] = st.stopped;
      if (st.status == "stopped") {
        log << "most stable point at " << coef << " = " << v << ": not found, the trace stopped: " << st.stopped << "\n";
        sens << coef << "," << num(v) << ",,," << no_derived << ",,stopped,\n";
      } else if (st.status == "unstable") {
        throw SolveError("sensitivity: no boundary traced at " + coef + " = " + num(v) +
                         " although the flow is unstable at " + m + " = " + num(base_options.mu_max));
      } else if (st.status == "stable") {
        log << "most stable point at " << coef << " = " << v << ": none below " << m << " = " << base_options.mu_max
            << " (stable, largest dominant growth there " << st.growth_at_mu_max << ")\n";
        sens << coef << "," << num(v) << ",,," << no_derived << ",,stable,\n";
        j["stable_below_mu_max"] = true;
        j["largest_growth_at_mu_max"] = st.growth_at_mu_max;
      } else {
        log << "most stable point at " << coef << " = " << v << ": " << a << " = " << e.along << ", " << m << " = " << e.mu
            << " (" << e.kind << ")\n";
        sens << coef << "," << num(v) << "," << num(e.along) << "," << num(e.mu) << "," << derived(p_at(ci, v), e.along, e.mu)
             << num(e.K) << "," << symmetry_code(e.symmetry) << "," << e.kind << "," << num(st.error) << "\n";
        j["error"] = st.error;
        largest = std::max(largest, st.error);
        j[a] = e.along;
        j[m] = e.mu;
        j["kind"] = e.kind;
      }
      r["entries"].push_back(j);
    }
    r["csv"] = sens.str();
    r["error"] = largest;
    return r;
  };

  // Every case's result travels as CBOR (doubles bit for bit) with its log, which is printed
  // in case order (live for the first unfinished case).
  CaseLog case_log(log, tasks.size());
  CaseOptions co;
  co.cost = cost;
  co.in_order = true;
  co.done = [&case_log](size_t i, const std::string& bytes) {
    case_log.done(i, nlohmann::json::from_cbor(bytes)["log"].get<std::string>());
  };
  const std::vector<std::string> results = run_cases(
      tasks.size(),
      [&](size_t i) {
        std::ostream& log = case_log.stream(i);
        const Task& t = tasks[i];
        nlohmann::json r = t.kind == Task::Reference ? reference(log)
                           : t.kind == Task::Family  ? family(t.ci, t.value, log)
                                                     : continuation(t.ci, log);
        r["log"] = case_log.text(i);
        const std::vector<std::uint8_t> b = nlohmann::json::to_cbor(r);
        return std::string(b.begin(), b.end());
      },
      co);
  for (size_t i = 0; i < tasks.size(); ++i) {
    const nlohmann::json r = nlohmann::json::from_cbor(results[i]);
    largest_error = std::max(largest_error, r["error"].get<double>());
    if (tasks[i].kind == Task::Reference) {
      summary["reference"] = r["reference"];
      summary["movement"] = r["movement"];
      for (const char* name : {"movement.csv", "prediction.csv", "reference.csv"}) out.write(name, r["files"][name].get<std::string>());
      continue;
    }
    (tasks[i].kind == Task::Family ? families : sens) << r["csv"].get<std::string>();
    for (const auto& j : r["entries"]) summary[tasks[i].kind == Task::Family ? "families" : "most_stable"].push_back(j);
  }
  summary["error"] = largest_error;
  out.write("families.csv", families.str());
  out.write("sensitivity.csv", sens.str());
  out.write_json("summary.json", summary);
  if (in.plot) {
    std::ostringstream g;
    g << "set terminal pngcairo noenhanced size 800,560 font 'Sans,10'\nset output OUT\nset datafile separator ','\n"
      << "set grid\nset key top right\nset xlabel '" << a << "'\nset ylabel '" << (derived_header.empty() ? m : derived_header.substr(0, derived_header.find(','))) << "'\n"
      << "set title 'neutral curves for each listed value'\n"
      << "plot ";
    // One line per family with traced points, named as families.csv names it (no shell), and
    // beside it, dashed in its colour, its first-order prediction from the reference curve.
    int drawn = 0;
    if (gradient && summary["reference"]["points"].get<size_t>() > 0)
      g << "'reference.csv' every ::1 using 1:" << (derived_header.empty() ? 2 : 3) << " with lines lw 3 lc rgb 'black' title 'reference (scene values)'", ++drawn;
    for (const auto& fam : summary["families"]) {
      if (!fam.contains("points") || fam["points"].get<size_t>() == 0) continue;
      const std::string c = fam["parameter"].get<std::string>(), v = num(fam["value"].get<double>());
      const std::string select = "((strcol(1) eq '" + c + "' && strcol(2) eq '" + v + "') ? $" + std::to_string(derived_header.empty() ? 4 : 5) + " : NaN)";
      const int colour = drawn + 1;
      g << (drawn++ ? ", " : "") << "'families.csv' every ::1 using 3:" << select << " with lines lw 2 lc " << colour
        << " title '" << c << " = " << v << "'";
      if (gradient && summary["reference"]["points"].get<size_t>() > 0)
        g << ", 'prediction.csv' every ::1 using 3:" << select << " with lines lw 1 dt 2 lc " << colour << " title '" << c
          << " = " << v << ", first order from the reference'";
    }
    g << "\n";
    if (drawn) out.plot("families.png", g.str());
    std::ostringstream h;
    h << "set terminal pngcairo noenhanced size 800,560 font 'Sans,10'\nset output OUT\nset datafile separator ','\n"
      << "set grid\nset key top left\nset xlabel 'parameter value'\nset ylabel 'largest stable " << m << "'\n"
      << "set title 'most stable point of the boundary, continued in each listed parameter'\nplot ";
    for (size_t i = 0; i < listed.size(); ++i)
      h << (i ? ", " : "") << "'sensitivity.csv' every ::1 using 2:((strcol(1) eq '" << listed[i]
        << "') ? $4 : NaN) with linespoints pt " << 7 - 2 * static_cast<int>(i % 3) << " lw 2 title 'in " << listed[i] << "'";
    h << "\n";
    if (!summary["most_stable"].empty()) out.plot("sensitivity.png", h.str());  // nothing to draw with steps = 0
  }
  return 0;
}

}  // namespace

SceneKind sensitivity_scene() {
  return {"sensitivity",
          "how the boundary moves with the material and wall parameters (granular flow: e_p and e_w): its most stable "
          "point and switches moved per sensitivity.delta by the gradient of one reference curve (movement.csv, "
          "reference.csv, prediction.csv), neutral curves for lists of their values, and the most stable point continued "
          "in each (families.csv, sensitivity.csv, summary.json, families.png, sensitivity.png with sensitivity.steps > 0); "
          "section 5",
          sensitivity_keys, check_sensitivity, run_sensitivity, nullptr, sensitivity_not_applicable, true};
}

}  // namespace nc
