// Scene base_sweep: the base state followed by pseudo-arclength continuation (LOCA) in one
// parameter, for each case of the scene (figure 5 of Wang, Jackson & Sundaresan 1997: mean
// velocity and flux against nubar for several widths).
#include <algorithm>
#include <iomanip>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "kinds.hpp"
#include "neutral/base/base_sweep.hpp"
#include "neutral/stability/stability_point.hpp"

namespace nc {
namespace {

std::vector<KeySpec> sweep_keys(const PdeProblem& problem) {
  const KeySpec par = parameter_key(problem, "sweep.parameter", presentation_of(problem).along, "the parameter to continue in");
  KeySpec from{"sweep.from", KeyType::Number};
  from.help = "start value of the continuation parameter";
  KeySpec to{"sweep.to", KeyType::Number};
  to.help = "end value of the continuation parameter";
  const KeySpec step = positive_key("sweep.max_step", "(to - from)/40", "largest continuation step (LOCA 'Max Step Size')");
  return {par, from, to, step, tolerance_key()};
}

// The sweep on `grid`; returns the largest error estimate, and writes the files only if it
// meets `tolerance` (0: always).
double sweep_on(const SceneInput& in, const Grid& grid, double tolerance, const OutputDir& out, std::ostream& log) {
  const BaseSystem system(*in.problem, grid);
  const BaseSystem check(*in.problem, check_grid(system.grid()));
  const auto params = in.problem->parameters();
  const std::string par = in.file.string("sweep.parameter");
  const int ip = in.problem->param_index(par);
  const double from = in.file.number("sweep.from"), to = in.file.number("sweep.to");
  const double max_step = in.file.number("sweep.max_step", std::abs(to - from) / 40);
  std::vector<std::vector<SweepPoint>> sweeps;
  for (const auto& c : in.cases) {
    try {
      sweeps.push_back(base_sweep(system, check, c.p, ip, from, to, max_step));
    } catch (const SolveError& e) {
      throw SolveError("base_sweep" + (c.varying.empty() ? std::string() : " at " + c.label()) + ": " + e.what());
    }
  }

  // Columns: the problem's sweep columns, then the continued and varying parameters not among
  // them; then an error column (relative, issue 10 item 1) per summary value among them, and
  // their largest.
  std::vector<std::string> cols = presentation_of(*in.problem).sweep_columns;
  for (const auto& n : in.varying_names)
    if (std::find(cols.begin(), cols.end(), n) == cols.end()) cols.push_back(n);
  if (std::find(cols.begin(), cols.end(), par) == cols.end()) cols.push_back(par);
  std::vector<std::string> summary_names;
  for (const auto& [name, value] : sweeps.front().front().summary) summary_names.push_back(name);
  std::vector<int> error_cols;  // index into the summary of each error column
  for (const auto& col : cols)
    for (size_t k = 0; k < summary_names.size(); ++k)
      if (summary_names[k] == col) error_cols.push_back(static_cast<int>(k));
  // The maxima of the columns the problem draws (figure 5: ubar and flux); by default every
  // summary column that is not a parameter.
  std::vector<std::string> drawn = presentation_of(*in.problem).sweep_plot;
  if (drawn.empty())
    for (const auto& name : summary_names)
      if (std::none_of(params.begin(), params.end(), [&](const ParamInfo& i) { return i.name == name; })) drawn.push_back(name);
  std::vector<int> ycols;
  for (const std::string& name : drawn) {
    const auto it = std::find(cols.begin(), cols.end(), name);
    if (it != cols.end()) ycols.push_back(static_cast<int>(it - cols.begin()));
  }

  std::ostringstream csv;
  for (size_t i = 0; i < cols.size(); ++i) csv << (i ? "," : "") << cols[i];
  for (int k : error_cols) csv << "," << summary_names[k] << "_error";
  csv << ",error\n";
  double largest_error = 0;
  nlohmann::json cases = nlohmann::json::array();
  for (size_t ci = 0; ci < in.cases.size(); ++ci) {
    const Case& c = in.cases[ci];
    const std::vector<SweepPoint>& pts = sweeps[ci];
    for (const SweepPoint& pt : pts) {
      for (size_t i = 0; i < cols.size(); ++i) csv << (i ? "," : "") << num(sweep_value(*in.problem, pt, cols[i]));
      double worst = 0;
      for (int k : error_cols) csv << "," << num(pt.errors[k]), worst = std::max(worst, pt.errors[k]);
      csv << "," << num(worst) << "\n";
      largest_error = std::max(largest_error, worst);
    }
    nlohmann::json j;
    for (const auto& v : c.varying) j[v.first] = v.second;
    j["points"] = pts.size();
    log << (c.varying.empty() ? std::string("sweep") : c.label()) << ": " << pts.size() << " continuation steps in "
        << par << " from " << from << " to " << to;
    for (int yc : ycols) {
      const std::string& name = cols[yc];
      const SweepPeak pk = sweep_peak(*in.problem, pts, par, name);
      j[name + "_max"] = pk.value;
      j[name + "_max_error"] = pk.error;
      j[name + "_argmax_" + par] = pk.at;
      log << "; max " << name << " = " << std::setprecision(5) << pk.value << " at " << par << " = " << pk.at;
    }
    log << "\n";
    cases.push_back(j);
  }
  if (tolerance > 0 && largest_error > tolerance) return largest_error;
  out.write("sweep.csv", csv.str());
  nlohmann::json summary;
  summary["scene"] = "base_sweep";
  summary["parameter"] = par;
  summary["N"] = system.grid().N;
  summary["N_check"] = check.grid().N;
  summary["error"] = largest_error;
  summary["cases"] = cases;
  if (tolerance > 0) summary["tolerance"] = tolerance;
  out.write_json("summary.json", summary);

  // One panel per drawn column.
  if (in.plot && ycols.empty()) log << "no plot: no summary value among the sweep's columns\n";
  if (in.plot && !ycols.empty()) {
    const int xcol = static_cast<int>(std::find(cols.begin(), cols.end(), par) - cols.begin());
    std::ostringstream g;
    g << "set terminal pngcairo noenhanced size " << 480 * ycols.size() << ",420 font 'Sans,10'\nset output OUT\n"
      << "set datafile separator ','\nset key top left\nset grid\nset multiplot layout 1," << ycols.size()
      << " title 'base state continued in " << par << " (LOCA arclength)'\n";
    for (int yc : ycols) {
      g << "set xlabel '" << par << "'\nset ylabel '" << cols[yc] << "'\nplot ";
      size_t offset = 1;
      for (size_t c = 0; c < in.cases.size(); ++c) {
        g << (c ? ", " : "") << "'sweep.csv' every ::" << offset << "::" << offset + sweeps[c].size() - 1
          << " using " << xcol + 1 << ":" << yc + 1 << " with lines lw 2 title '"
          << (in.cases[c].varying.empty() ? cols[yc] : in.cases[c].label()) << "'";
        offset += sweeps[c].size();
      }
      g << "\n";
    }
    g << "unset multiplot\n";
    out.plot("sweep.png", g.str());
  }
  return largest_error;
}

// discretization.tolerance: the scene's N, raised by factors of 1.5 until the largest estimate
// of every row meets it (issue 10, item 2).
int run_base_sweep(const SceneInput& in, const OutputDir& out, std::ostream& log) {
  const double tolerance = read_tolerance(in);
  GridSpec spec = in.grid;
  // fd stops at kSparseFrom, the largest fd N the kind takes as input: LOCA's continuation
  // factors dense base Jacobians (scene.cpp's dense_only); before, the ladder climbed to 1000.
  const int cap = in.grid.method == Method::FiniteDifference ? kSparseFrom : 1000;
  const std::vector<int> ladder = tolerance_ladder(in.grid.N, std::max(in.grid.N, cap), tolerance);
  for (int N : ladder) {
    spec.N = N;
    const double e = sweep_on(in, spec.make(), tolerance, out, log);
    if (tolerance == 0 || e <= tolerance) return 0;
    if (N == ladder.back()) throw SolveError(tolerance_not_met(in, "", e, N, "the largest over the sweep's rows"));
    log << "discretization.tolerance = " << tolerance << ": N = " << N << " reaches " << std::setprecision(2) << e
        << ", raising N\n";
  }
  return 0;
}

void check_sweep(const SceneInput& in) {
  check_parameter_key(in, "sweep.parameter");
  const std::string par = in.file.string("sweep.parameter");
  const auto params = in.problem->parameters();
  const int ip = in.problem->param_index(par);
  const auto& info = params[ip];
  for (const std::string key : {"sweep.from", "sweep.to"}) {
    const double v = in.file.number(key, 0);
    if (!info.range.contains(v)) in.file.fail(key, "'" + key + "' = " + num(v) + " is outside the range of " + par + " (" + info.help + ")");
    for (const auto& c : in.cases) {
      std::vector<double> p = c.p;
      p[ip] = v;
      const auto [name, rule] = in.problem->check_parameters(p.data());
      if (!name.empty()) in.file.fail(key, "'" + key + "' breaks the rule " + rule);
    }
  }
  if (in.file.number("sweep.from") == in.file.number("sweep.to"))
    in.file.fail("sweep.to", "'sweep.to' must differ from 'sweep.from'");
}

}  // namespace

SceneKind base_sweep_scene() {
  return {"base_sweep", "base state continued in one parameter by LOCA (sweep.csv, summary.json, sweep.png); figure 5",
          sweep_keys, check_sweep, run_base_sweep};
}

}  // namespace nc
