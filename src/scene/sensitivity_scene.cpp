// Scene sensitivity: how the stability boundary moves with the restitution coefficients
// (section 5 of Wang, Jackson & Sundaresan 1997: the stable domain grows with e_p; at e_p = 1
// the flow was stable at every width tried).
//
// 1. Families: a whole neutral curve (the neutral_curve scene's tracer, `neutral:` keys) for
//    each value listed under sensitivity.e_p and sensitivity.e_w, the other coefficient at the
//    scene's value.
// 2. The most stable point of the boundary (the largest critical width, near nubar = `near`)
//    continued in each coefficient over `steps` values spanning its list: at each value the
//    boundary is traced over a window of nubar around the previous point's nubar, and its
//    maximum taken. A maximum at a branch switch is the codimension-2 point the tracer locates
//    by secant (exact); a smooth maximum is refined by the parabola through it and its two
//    neighbours.
// A value at which no boundary lies below neutral.mu_max is reported as stable there, with the
// largest dominant growth found at mu_max (full spectra), never as a failure or a number.
#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>
#include <cstdint>
#include <tuple>

#include <nlohmann/json.hpp>

#include "kinds.hpp"
#include "parabola.hpp"
#include "neutral/base/base_state.hpp"
#include "neutral/core/parallel_cases.hpp"
#include "neutral/neutral/brute_force.hpp"

namespace nc {
namespace {

std::vector<KeySpec> sensitivity_keys(const PdeProblem& problem) {
  std::vector<KeySpec> k = neutral_trace_keys(problem);
  for (const char* name : {"sensitivity.e_p", "sensitivity.e_w"}) {
    KeySpec v{name, KeyType::Number};
    v.list_allowed = true;
    v.min = 0;
    v.max = 1;
    v.default_text = "[]";
    v.help = std::string("values of ") + (name + 12) + ": one neutral curve each, and the ends of the most stable point's continuation";
    k.push_back(v);
  }
  k.push_back(positive_key("sensitivity.near", "0.3", "nubar near which the most stable point is sought"));
  k.push_back(positive_key("sensitivity.window", "0.04", "half-width in nubar of the local trace at each continuation step"));
  k.push_back(integer_key("sensitivity.steps", "5", 0, 200, "continuation values of the most stable point per coefficient (0: none)"));
  return k;
}

// The coefficients vary under sensitivity:, so the parameters themselves must be single values.
void check_sensitivity(const SceneInput& in) {
  check_trace_keys(in);
  for (const std::string coef : {"e_p", "e_w"}) {
    if (in.file.numbers("sensitivity." + coef, {}).empty()) continue;
    bool found = false;
    for (const auto& p : in.problem->parameters()) found = found || p.name == coef;
    if (!found) in.file.fail("sensitivity." + coef, "problem " + in.problem->name() + " has no parameter " + coef);
  }
  if (in.cases.size() <= 1) return;
  for (const auto& info : in.problem->parameters())
    if (info.name == in.varying_names.at(0))
      in.file.fail(info.yaml_path(), "a sensitivity scene takes single parameter values; list e_p or e_w under sensitivity:");
}

struct Extreme {
  bool found = false;
  double along = 0, mu = 0, K = 0;
  Symmetry symmetry = Symmetry::Symmetric;
  std::string kind;  // switch, smooth, edge
};

// The largest critical mu of a traced curve: at a switch (exact), smooth (parabola), or at an
// end of the traced range (the window must move on).
Extreme most_stable(const NeutralCurve& c) {
  Extreme e;
  if (c.points.empty()) return e;
  size_t k = 0;
  for (size_t i = 1; i < c.points.size(); ++i)
    if (c.points[i].mu > c.points[k].mu) k = i;
  const CurvePoint& top = c.points[k];
  e = {true, top.along, top.mu, top.K, top.symmetry, "smooth"};
  for (const auto& s : c.switches)
    if (std::abs(s.along - top.along) < 1e-9) e.kind = "switch";  // s.mu is the new branch's width there
  if (e.kind == "switch") return e;
  if (k == 0 || k + 1 == c.points.size()) {
    e.kind = "edge";
    return e;
  }
  const CurvePoint &a = c.points[k - 1], &b = c.points[k + 1];
  if (a.branch != top.branch || b.branch != top.branch) return e;  // a kink the switch list missed: keep the point
  std::tie(e.along, e.mu) = parabola_vertex(a.along, top.along, b.along, a.mu, top.mu, b.mu);
  return e;
}

int run_sensitivity(const SceneInput& in, const OutputDir& out, std::ostream& log) {
  const auto& f = in.file;
  const TraceOptions base_options = read_trace_options(in);
  const auto params = in.problem->parameters();
  const std::string a = params[base_options.along].name, m = params[base_options.mu].name;
  const double near = f.number("sensitivity.near", 0.3), window = f.number("sensitivity.window", 0.04);
  const int steps = f.integer("sensitivity.steps", 5);
  const Grid grid = in.grid.make();
  std::vector<double> p0 = in.cases.at(0).p;

  std::ostringstream families, sens;
  nlohmann::json summary;
  summary["families"] = nlohmann::json::array();
  summary["most_stable"] = nlohmann::json::array();
  families << "parameter,value," << a << "," << m << ",d_over_delta,K,frequency,speed,symmetry,branch,onset,error\n";
  sens << "parameter,value," << a << "," << m << ",d_over_delta,K,symmetry,kind,error\n";
  double largest_error = 0;
  auto d_over_delta = [&](std::vector<double> p, double along, double mu) {
    p[base_options.along] = along;
    p[base_options.mu] = mu;
    const auto d = in.problem->derived_columns(p.data());
    return d.empty() ? mu : d[0].second;
  };
  // The largest dominant growth at mu_max over a few values of `along`: the evidence for
  // "stable throughout" when no boundary is found.
  auto growth_at_top = [&](std::vector<double> p, const TraceOptions& o) {
    double g = -HUGE_VAL;
    for (double t : {0.0, 0.5, 1.0}) {
      p[o.along] = o.from + t * (o.to - o.from);
      p[o.mu] = o.mu_max;
      g = std::max(g, dominant_growth(*in.problem, grid, p, o.K_grid).mode.growth());
    }
    return g;
  };

  // The cases, in the order a serial run writes them: each listed value's family, then the
  // coefficient's continuation of the most stable point (one case: each step starts from the
  // previous step's point). Estimated cost: the nubar length traced, plus 0.05 per trace for
  // its start (a rough guess; it only orders the queue).
  struct Task {
    std::string coef;
    double value = 0;
    bool chain = false;
  };
  std::vector<Task> tasks;
  std::vector<double> cost;
  for (const std::string coef : {"e_p", "e_w"}) {
    const std::vector<double> values = f.numbers("sensitivity." + coef, {});
    if (values.empty()) continue;
    for (double v : values) tasks.push_back({coef, v, false}), cost.push_back(base_options.to - base_options.from + 0.05);
    if (steps > 0) tasks.push_back({coef, 0, true}), cost.push_back(steps * (2 * window + 0.05));
  }
  // 1. A family: its rows of families.csv, its entry of summary.json's families.
  auto family = [&](const std::string& coef, double v) {
    const int ci = in.problem->param_index(coef);
    std::ostringstream log, rows;
    nlohmann::json r{{"entries", nlohmann::json::array()}, {"error", 0.0}};
    auto done = [&] {
      r["log"] = log.str();
      r["csv"] = rows.str();
      return r;
    };
    std::vector<double> p = p0;
    p[ci] = v;
    log << "family " << coef << " = " << v << ":" << std::endl;
    TraceOptions o = base_options;
    o.progress = [&log](const std::string& line) { log << line << std::endl; };
    const NeutralCurve c = trace_neutral_curve(*in.problem, grid, p, o);
    nlohmann::json j{{"parameter", coef}, {"value", v}};
    if (c.points.empty()) {
      const double g = growth_at_top(p, o);
      if (g < 0) {
        j["stable_below_mu_max"] = true;
        j["largest_growth_at_mu_max"] = g;
        log << "  no boundary below " << m << " = " << o.mu_max << ": stable (largest dominant growth there " << g << ")\n";
        r["entries"].push_back(j);
        return done();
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
    const CurveErrors err = estimate_curve_errors(*in.problem, grid, p, o, c);
    for (size_t k = 0; k < c.points.size(); ++k) {
      const CurvePoint& pt = c.points[k];
      rows << coef << "," << num(v) << "," << num(pt.along) << "," << num(pt.mu) << ","
           << num(d_over_delta(p, pt.along, pt.mu)) << "," << num(pt.K) << "," << num(pt.omega) << ","
           << num(pt.speed) << "," << symmetry_code(pt.symmetry) << "," << pt.branch << ","
           << (pt.long_wave ? "long-wave" : "finite-K") << "," << num(err.rows[k]) << "\n";
    }
    j["error"] = err.largest;
    r["error"] = err.largest;
    const Extreme e = most_stable(c);
    j["points"] = c.points.size();
    j["switches"] = c.switches.size();
    j["most_stable"] = {{a, e.along}, {m, e.mu}, {"kind", e.kind}};
    r["entries"].push_back(j);
    return done();
  };
  // 2. The most stable point continued in the coefficient: its rows of sensitivity.csv, its
  // entries of summary.json's most_stable.
  auto chain = [&](const std::string& coef) {
    const int ci = in.problem->param_index(coef);
    const std::vector<double> values = f.numbers("sensitivity." + coef, {});
    std::ostringstream log, sens;
    nlohmann::json r{{"entries", nlohmann::json::array()}, {"error", 0.0}};
    double largest_error = 0;
    const double lo = *std::min_element(values.begin(), values.end()), hi = *std::max_element(values.begin(), values.end());
    double centre = near;
    const int n_values = hi > lo ? steps : 1;  // one listed value: one point
    for (int k = 0; k < n_values; ++k) {
      const double v = n_values == 1 ? lo : lo + (hi - lo) * k / (n_values - 1);
      std::vector<double> p = p0;
      p[ci] = v;
      TraceOptions o = base_options;
      Extreme e;
      double e_error = 0;  // the largest estimate of the window's rows and switches (a bound for its maximum)
      nlohmann::json j{{"parameter", coef}, {"value", v}};
      // Move the window until the maximum is inside it (at most four moves).
      for (int move = 0; move < 5; ++move) {
        o.from = std::max(centre - window, 1e-3);
        o.to = centre + window;
        o.chunk = window;
        const NeutralCurve c = trace_neutral_curve(*in.problem, grid, p, o);
        if (c.points.empty()) break;
        e = most_stable(c);
        e_error = estimate_curve_errors(*in.problem, grid, p, o, c).largest;
        if (!c.complete) {
          // Traced part-way: the maximum counts only if the curve went on past it.
          j["stopped"] = c.message;
          if (e.kind == "edge" || std::abs(e.along - c.points.back().along) < 1e-12) {
            e.found = false;
            break;
          }
        }
        centre = e.along;
        if (e.kind != "edge") break;
      }
      if (!e.found && j.contains("stopped")) {
        log << "most stable point at " << coef << " = " << v << ": not found, the trace stopped: " << j["stopped"].get<std::string>() << "\n";
        sens << coef << "," << num(v) << ",,,,,,stopped,\n";
        r["entries"].push_back(j);
        continue;
      }
      if (!e.found) {
        const double g = growth_at_top(p, o);
        if (g >= 0)
          throw SolveError("sensitivity: no boundary traced at " + coef + " = " + num(v) +
                           " although the flow is unstable at " + m + " = " + num(o.mu_max));
        log << "most stable point at " << coef << " = " << v << ": none below " << m << " = " << o.mu_max
            << " (stable, largest dominant growth there " << g << ")\n";
        sens << coef << "," << num(v) << ",,,,,,stable,\n";
        j["stable_below_mu_max"] = true;
        j["largest_growth_at_mu_max"] = g;
        r["entries"].push_back(j);
        continue;
      }
      log << "most stable point at " << coef << " = " << v << ": " << a << " = " << e.along << ", " << m << " = " << e.mu
          << " (" << e.kind << ")\n";
      sens << coef << "," << num(v) << "," << num(e.along) << "," << num(e.mu) << "," << num(d_over_delta(p, e.along, e.mu))
           << "," << num(e.K) << "," << symmetry_code(e.symmetry) << "," << e.kind << "," << num(e_error) << "\n";
      j["error"] = e_error;
      largest_error = std::max(largest_error, e_error);
      j[a] = e.along;
      j[m] = e.mu;
      j["kind"] = e.kind;
      r["entries"].push_back(j);
    }
    r["error"] = largest_error;
    r["log"] = log.str();
    r["csv"] = sens.str();
    return r;
  };
  // Each case's result travels as CBOR (doubles bit for bit); its log is printed in case order.
  CaseOptions co;
  co.cost = cost;
  co.in_order = true;
  co.done = [&log](size_t, const std::string& bytes) { log << nlohmann::json::from_cbor(bytes)["log"].get<std::string>() << std::flush; };
  const std::vector<std::string> results = run_cases(
      tasks.size(),
      [&](size_t i) {
        const nlohmann::json r = tasks[i].chain ? chain(tasks[i].coef) : family(tasks[i].coef, tasks[i].value);
        const std::vector<std::uint8_t> b = nlohmann::json::to_cbor(r);
        return std::string(b.begin(), b.end());
      },
      co);
  for (size_t i = 0; i < tasks.size(); ++i) {
    const nlohmann::json r = nlohmann::json::from_cbor(results[i]);
    (tasks[i].chain ? sens : families) << r["csv"].get<std::string>();
    for (const auto& j : r["entries"]) summary[tasks[i].chain ? "most_stable" : "families"].push_back(j);
    largest_error = std::max(largest_error, r["error"].get<double>());
  }
  summary["error"] = largest_error;
  out.write("families.csv", families.str());
  out.write("sensitivity.csv", sens.str());
  out.write_json("summary.json", summary);
  if (in.plot) {
    std::ostringstream g;
    g << "set terminal pngcairo noenhanced size 800,560 font 'Sans,10'\nset output OUT\nset datafile separator ','\n"
      << "set grid\nset key top right\nset xlabel '" << a << "'\nset ylabel 'd/Delta'\n"
      << "set title 'neutral curves for each restitution coefficient: stable above, unstable below'\n"
      << "plot ";
    // One line per family with traced points, named as families.csv names it (no shell).
    int drawn = 0;
    for (const auto& fam : summary["families"]) {
      if (!fam.contains("points") || fam["points"].get<size_t>() == 0) continue;
      const std::string c = fam["parameter"].get<std::string>(), v = num(fam["value"].get<double>());
      g << (drawn++ ? ", " : "") << "'families.csv' every ::1 using 3:((strcol(1) eq '" << c << "' && strcol(2) eq '" << v
        << "') ? $5 : NaN) with lines lw 2 title '" << c << " = " << v << "'";
    }
    g << "\n";
    if (drawn) out.plot("families.png", g.str());
    std::ostringstream h;
    h << "set terminal pngcairo noenhanced size 800,560 font 'Sans,10'\nset output OUT\nset datafile separator ','\n"
      << "set grid\nset key top left\nset xlabel 'restitution coefficient'\nset ylabel 'largest stable " << m << "'\n"
      << "set title 'most stable point of the boundary, continued in e_p and in e_w'\n"
      << "plot 'sensitivity.csv' every ::1 using 2:((strcol(1) eq 'e_p') ? $4 : NaN) with linespoints pt 7 lw 2 title 'in e_p', "
      << "'sensitivity.csv' every ::1 using 2:((strcol(1) eq 'e_w') ? $4 : NaN) with linespoints pt 5 lw 2 title 'in e_w'\n";
    if (!summary["most_stable"].empty()) out.plot("sensitivity.png", h.str());  // nothing to draw with steps = 0
  }
  return 0;
}

}  // namespace

SceneKind sensitivity_scene() {
  return {"sensitivity",
          "neutral curves for lists of e_p and e_w, and the most stable point continued in each (families.csv, "
          "sensitivity.csv, summary.json, families.png, sensitivity.png with sensitivity.steps > 0); section 5",
          sensitivity_keys, check_sensitivity, run_sensitivity, nullptr, true};
}

}  // namespace nc
