// Scene base_sweep: the base state followed by pseudo-arclength continuation (LOCA) in one
// parameter, for each case of the scene (figure 5 of Wang, Jackson & Sundaresan 1997: mean
// velocity and flux against nubar for several widths).
#include <algorithm>
#include <iomanip>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "kinds.hpp"
#include "parabola.hpp"
#include "neutral/base/base_state.hpp"
#include "neutral/continuation/arclength.hpp"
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

// Where along the sampled curve `col` peaks: the vertex of the parabola through the largest
// sample and its neighbours (the curve is smooth; the steps are small).
std::pair<double, double> peak(const std::vector<std::vector<double>>& rows, int xcol, int col) {
  size_t m = 0;
  for (size_t i = 1; i < rows.size(); ++i)
    if (rows[i][col] > rows[m][col]) m = i;
  if (m == 0 || m + 1 >= rows.size()) return {rows[m][xcol], rows[m][col]};
  return parabola_vertex(rows[m - 1][xcol], rows[m][xcol], rows[m + 1][xcol], rows[m - 1][col], rows[m][col],
                         rows[m + 1][col]);
}

// The sweep on `grid`; returns the largest error estimate, and writes the files only if it
// meets `tolerance` (0: always).
double sweep_on(const SceneInput& in, const Grid& grid, double tolerance, const OutputDir& out, std::ostream& log) {
  const BaseSystem system(*in.problem, grid);
  const auto params = in.problem->parameters();
  const std::string par = in.file.string("sweep.parameter");
  const int ip = in.problem->param_index(par);
  const double from = in.file.number("sweep.from"), to = in.file.number("sweep.to");
  const double max_step = in.file.number("sweep.max_step", std::abs(to - from) / 40);

  // Columns: the problem's sweep columns, then the continued and varying parameters not among them.
  std::vector<std::string> cols = presentation_of(*in.problem).sweep_columns;
  for (const auto& n : in.varying_names)
    if (std::find(cols.begin(), cols.end(), n) == cols.end()) cols.push_back(n);
  if (std::find(cols.begin(), cols.end(), par) == cols.end()) cols.push_back(par);

  // Error columns (relative, issue 10 item 1) at the end: one per summary value among the
  // columns, then their largest.
  const BaseSystem check(*in.problem, check_grid(system.grid()));
  std::vector<std::string> summary_names;
  {
    // The names only: from the problem's guess, no solve (a failure belongs to the sweep).
    BaseState guess;
    guess.p = in.cases.front().p;
    guess.x = system.guess(guess.p);
    for (const auto& [name, value] : summarize(system, guess)) summary_names.push_back(name);
  }
  std::vector<int> error_cols;  // index into the summary of each error column
  for (const auto& col : cols)
    for (size_t k = 0; k < summary_names.size(); ++k)
      if (summary_names[k] == col) error_cols.push_back(static_cast<int>(k));
  std::ostringstream csv;
  for (size_t i = 0; i < cols.size(); ++i) csv << (i ? "," : "") << cols[i];
  for (int k : error_cols) csv << "," << summary_names[k] << "_error";
  csv << ",error\n";
  double largest_error = 0;
  nlohmann::json cases = nlohmann::json::array();
  std::vector<std::vector<std::vector<double>>> all_rows;
  for (const auto& c : in.cases) {
    std::vector<double> p = c.p;
    p[ip] = from;
    const BaseState start = solve_base_state(system, p);
    ArclengthOptions o;
    o.parameter = par;
    o.start = from;
    o.stop = to;
    o.initial_step = max_step / 4;
    o.max_step = max_step;
    o.min_step = 1e-6 * max_step;
    o.tolerance = 1e-8;
    const ArclengthResult r = continue_arclength(system, start.x, start.p, o);
    if (!r.finished)
      throw SolveError("base_sweep" + (c.varying.empty() ? std::string() : " at " + c.label()) + ": " + r.message);
    std::vector<std::vector<double>> rows, row_errors;
    for (const auto& pt : r.points) {
      BaseState st;
      st.x = pt.x;
      st.p = p;
      st.p[ip] = pt.value;
      st.p = system.with_unknowns(st.x, st.p);
      const auto s = summarize(system, st);
      std::vector<double> row;
      for (const auto& col : cols) {
        double v = 0;
        bool found = false;
        for (const auto& [name, value] : s)
          if (name == col) v = value, found = true;
        if (!found) v = st.p[in.problem->param_index(col)];
        row.push_back(v);
      }
      rows.push_back(row);
      const std::vector<double> e = summary_errors(system, st, check);
      std::vector<double> re;
      double worst = 0;
      for (int k : error_cols) re.push_back(e[k]), worst = std::max(worst, e[k]);
      re.push_back(worst);
      largest_error = std::max(largest_error, worst);
      row_errors.push_back(re);
    }
    for (size_t r = 0; r < rows.size(); ++r) {
      for (size_t i = 0; i < rows[r].size(); ++i) csv << (i ? "," : "") << num(rows[r][i]);
      for (double e : row_errors[r]) csv << "," << num(e);
      csv << "\n";
    }
    nlohmann::json j;
    for (const auto& v : c.varying) j[v.first] = v.second;
    j["points"] = rows.size();
    const int xcol = static_cast<int>(std::find(cols.begin(), cols.end(), par) - cols.begin());
    log << (c.varying.empty() ? std::string("sweep") : c.label()) << ": " << rows.size() << " continuation steps in "
        << par << " from " << from << " to " << to;
    for (const std::string name : {"ubar", "flux"}) {
      const auto it = std::find(cols.begin(), cols.end(), name);
      if (it == cols.end()) continue;
      const int col = static_cast<int>(it - cols.begin());
      const auto [xm, ym] = peak(rows, xcol, col);
      j[name + "_max"] = ym;
      // The estimate of the samples the vertex is drawn through (the vertex adds the step's
      // interpolation error, not a discretisation error).
      size_t m = 0;
      for (size_t i = 1; i < rows.size(); ++i)
        if (rows[i][col] > rows[m][col]) m = i;
      const size_t ec = std::find(error_cols.begin(), error_cols.end(),
                                  static_cast<int>(std::find(summary_names.begin(), summary_names.end(), name) - summary_names.begin())) -
                        error_cols.begin();
      double e = 0;
      for (size_t i = m == 0 ? 0 : m - 1; i <= std::min(rows.size() - 1, m + 1); ++i) e = std::max(e, row_errors[i][ec]);
      j[name + "_max_error"] = e;
      j[name + "_argmax_" + par] = xm;
      log << "; max " << name << " = " << std::setprecision(5) << ym << " at " << par << " = " << xm;
    }
    log << "\n";
    cases.push_back(j);
    all_rows.push_back(rows);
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

  // One panel per column the problem draws (figure 5: ubar and flux); by default every summary
  // column that is not a parameter.
  std::vector<int> ycols;
  std::vector<std::string> drawn = presentation_of(*in.problem).sweep_plot;
  if (drawn.empty())
    for (const auto& name : summary_names)
      if (std::none_of(params.begin(), params.end(), [&](const ParamInfo& i) { return i.name == name; })) drawn.push_back(name);
  for (const std::string& name : drawn) {
    const auto it = std::find(cols.begin(), cols.end(), name);
    if (it != cols.end()) ycols.push_back(static_cast<int>(it - cols.begin()));
  }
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
        g << (c ? ", " : "") << "'sweep.csv' every ::" << offset << "::" << offset + all_rows[c].size() - 1
          << " using " << xcol + 1 << ":" << yc + 1 << " with lines lw 2 title '"
          << (in.cases[c].varying.empty() ? cols[yc] : in.cases[c].label()) << "'";
        offset += all_rows[c].size();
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
