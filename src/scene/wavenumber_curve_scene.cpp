// Scene wavenumber_curve: the neutral curve mu(K) of one branch at fixed other parameters (the
// neutral curve of plane Poiseuille flow in (alpha, Re), of Rayleigh-Benard convection in
// (k, Ra)), traced in K by bordered pseudo-arclength continuation through its folds; its
// minimum refined to the critical point (critical.json under the problem's own names).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "kinds.hpp"
#include "neutral/neutral/wavenumber_curve.hpp"

namespace nc {
namespace {

std::vector<KeySpec> curve_keys(const PdeProblem& problem) {
  const KeySpec mu = parameter_key(problem, "curve.solve_for", "",
                                   "the parameter solved for at each wavenumber (its scene value is the guess at curve.K)");
  const KeySpec s = symmetry_key(problem, "curve.symmetry", "the symmetry class of the branch (either: the least stable at curve.K)");
  KeySpec verify{"curve.verify", KeyType::Bool};
  verify.default_text = "true";
  verify.help = "check every traced point by an independent dense eigenvalue solve (column growth: the real part of the QZ eigenvalue nearest the traced one)";
  return {mu,
          positive_key("curve.K", "", "the wavenumber of the first point, near the critical one"),
          s,
          positive_key("curve.K_min", "0.1", "tracing ends where the wavenumber falls to this"),
          positive_key("curve.K_max", "10", "tracing ends where the wavenumber rises to this"),
          positive_key("curve.mu_max", "1e6", "tracing ends at the first point where solve_for exceeds this"),
          positive_key("curve.max_step", "0.05", "largest arclength step (in wavenumber and ln solve_for)"),
          integer_key("curve.max_steps", "400", 10, 100000, "most continuation steps in each direction"),
          verify, tolerance_key()};
}

void check_curve(const SceneInput& in) {
  const auto& f = in.file;
  if (in.cases.size() != 1) f.fail("", "a wavenumber_curve scene takes single parameter values");
  const std::string name = f.string("curve.solve_for");
  const auto params = in.problem->parameters();
  const auto it = std::find_if(params.begin(), params.end(), [&](const ParamInfo& p) { return p.name == name; });
  if (it == params.end() || !it->user_set())
    f.fail("curve.solve_for", "'curve.solve_for' = " + name + " is not a parameter of problem " + in.problem->name());
  const double K = f.number("curve.K"), lo = f.number("curve.K_min"), hi = f.number("curve.K_max");
  if (!(lo < K)) f.fail("curve.K_min", "'curve.K_min' must be below curve.K");
  if (!(K < hi)) f.fail("curve.K_max", "'curve.K_max' must be above curve.K");
  const double guess = in.cases[0].p[in.problem->param_index(name)];
  if (!(guess < f.number("curve.mu_max")))
    f.fail("curve.mu_max", "'curve.mu_max' must be above the starting value of " + name);
}

int run_curve(const SceneInput& in, const OutputDir& out, std::ostream& log) {
  const auto& f = in.file;
  WavenumberCurveOptions o;
  o.solve_for = f.string("curve.solve_for");
  o.K = f.number("curve.K");
  const std::string cls = f.string("curve.symmetry");
  const Symmetry only = cls == "A" ? Symmetry::Antisymmetric : Symmetry::Symmetric;
  if (cls != "either") o.only = &only;
  o.K_min = f.number("curve.K_min");
  o.K_max = f.number("curve.K_max");
  o.mu_max = f.number("curve.mu_max");
  o.max_step = f.number("curve.max_step");
  o.max_steps = f.integer("curve.max_steps");
  o.progress = [&log](const std::string& line) { log << line << std::endl; };
  const bool verify = f.boolean("curve.verify");
  const std::vector<double>& p = in.cases[0].p;
  const PdeProblem& problem = *in.problem;
  // The scene's N, raised by factors of 1.5 until the rows' and the critical point's estimates
  // meet discretization.tolerance (if set); the whole curve traced again at each N, as the
  // neutral_curve scene does (traced_boundary.hpp).
  const double tolerance = read_tolerance(in);
  const int mu = problem.param_index(o.solve_for);
  const std::vector<int> ladder = tolerance_ladder(in.grid.N, std::max(in.grid.N, 300), tolerance);
  GridSpec spec = in.grid;
  Grid grid;
  WavenumberCurve curve;
  std::vector<FixedKError> row_errors;
  PointErrors err;
  for (int N : ladder) {
    spec.N = N;
    grid = spec.make();
    curve = trace_wavenumber_curve(problem, grid, p, o);
    if (!curve.complete) throw SolveError("neutral curve in " + presentation_of(problem).wavenumber + ": " + curve.message);
    // Every row re-converged on the check grid (issue 10; neutral_errors.hpp).
    row_errors = estimate_wavenumber_curve_errors(problem, grid, p, mu, curve);
    err = estimate_point_errors(problem, grid, curve.critical, mu);
    double largest = err.largest();
    for (const auto& r : row_errors) largest = std::max(largest, r.error);
    if (tolerance == 0 || largest <= tolerance) break;
    if (N == ladder.back()) throw SolveError(tolerance_not_met(in, "", largest, N, "the largest over the rows and the critical point"));
    log << "discretization.tolerance = " << tolerance << ": N = " << N << " reaches " << std::setprecision(2) << largest
        << ", tracing again at a finer N\n";
  }

  const std::string kn = presentation_of(problem).wavenumber, mn = o.solve_for, cn = presentation_of(problem).speed;
  double largest_row = 0;
  std::ostringstream csv;
  csv << kn << "," << mn << ",omega," << cn << ",branch" << (verify ? ",growth" : "") << ",error,error_of\n";
  double worst = 0;
  for (size_t i = 0; i < curve.points.size(); ++i) {
    const WavenumberCurvePoint& pt = curve.points[i];
    csv << num(pt.K) << "," << num(pt.mu) << "," << num(pt.omega) << "," << num(pt.speed()) << ","
        << (pt.lower ? "lower" : "upper");
    if (verify) {
      // Independent of the bordered system: the eigenvalue of the dense (QZ) spectrum there
      // nearest to the traced Omega = i omega; its real part is the growth rate.
      std::vector<double> q = p;
      q[mu] = pt.mu;
      const StabilityPoint sp(problem, grid, q);
      const auto raw = sp.dispersion().raw(pt.K, curve.symmetry);
      const double growth = nearest_eigenpair(raw, cd(0, pt.omega)).omega.real();
      worst = std::max(worst, std::abs(growth));
      csv << "," << num(growth);
    }
    largest_row = std::max(largest_row, row_errors[i].error);
    csv << "," << num(row_errors[i].error) << "," << (row_errors[i].of_K ? kn : mn) << "\n";
  }
  out.write("neutral_curve.csv", csv.str());

  const WavenumberCurvePoint& lowest = curve.points[curve.minimum];
  nlohmann::json crit = critical_point_json(problem, grid, curve.critical, mu);
  add_point_errors(crit, problem, err, mu);  // the critical point re-converged on the check grid
  crit["traced_minimum"] = {{mn, lowest.mu}, {kn, lowest.K}};
  out.write_json("critical.json", crit);

  nlohmann::json s;
  s["points"] = curve.points.size();
  s["symmetry"] = std::string(1, symmetry_code(curve.symmetry));
  s["N"] = grid.N;
  s["folds"] = nlohmann::json::array();
  for (int i : curve.folds) s["folds"].push_back({{kn, curve.points[i].K}, {mn, curve.points[i].mu}});
  s["ends"] = {{{kn, curve.points.front().K}, {mn, curve.points.front().mu}},
               {{kn, curve.points.back().K}, {mn, curve.points.back().mu}}};
  s["critical"] = {{mn, curve.critical.mu}, {kn, curve.critical.K}, {cn, curve.critical.speed()}};
  if (verify) s["max_abs_dense_growth"] = worst;
  s["error"] = std::max(err.largest(), largest_row);
  s["rows_error"] = largest_row;
  s["N_check"] = err.check_N;
  if (tolerance > 0) s["tolerance"] = tolerance;
  out.write_json("summary.json", s);

  log << std::setprecision(9) << "neutral curve (" << problem.name() << ", " << grid.describe() << ", class "
      << symmetry_code(curve.symmetry) << "): " << curve.points.size() << " points, " << curve.folds.size()
      << " folds in " << kn << "; critical " << mn << " = " << curve.critical.mu << ", " << kn << " = " << curve.critical.K
      << ", " << cn << " = " << curve.critical.speed() << " (traced minimum " << mn << " = " << lowest.mu << ")\n";
  for (int i : curve.folds) log << "  fold at " << kn << " = " << curve.points[i].K << ", " << mn << " = " << curve.points[i].mu << "\n";
  if (verify) log << "  largest |growth| of the dense spectra at the traced points: " << worst << "\n";

  if (in.plot) {
    // A curve that folds in K (a tongue) is drawn as K against mu, mu logarithmic when it spans
    // a decade; a single-valued one as mu against K.
    const bool tongue = !curve.folds.empty();
    double lo = curve.points.front().mu, hi = lo;
    for (const auto& pt : curve.points) lo = std::min(lo, pt.mu), hi = std::max(hi, pt.mu);
    const bool log_mu = hi > 10 * lo;
    const std::string x = tongue ? "2" : "1", y = tongue ? "1" : "2";
    std::ostringstream g;
    g << "set terminal pngcairo noenhanced size 800,560 font 'Sans,10'\nset output OUT\nset datafile separator ','\n"
      << "set grid\nset key top right\nset xlabel '" << (tongue ? mn : kn) << "'\nset ylabel '" << (tongue ? kn : mn) << "'\n"
      << (log_mu ? (tongue ? "set logscale x\n" : "set logscale y\n") : "")
      << "set title 'neutral curve of " << problem.name() << " (bordered continuation in " << kn << ", N = " << grid.N
      << "): " << mn << "_c = " << num(curve.critical.mu) << " at " << kn << " = " << num(curve.critical.K) << "'\n"
      << "plot 'neutral_curve.csv' every ::1 using " << x << ":((strcol(5) eq 'lower') ? $" << y
      << " : NaN) with linespoints pt 7 ps 0.5 lw 2 lc rgb 'black' title 'lower branch (" << kn << " < " << kn << "_c side)', "
      << "'neutral_curve.csv' every ::1 using " << x << ":((strcol(5) eq 'upper') ? $" << y
      << " : NaN) with linespoints pt 7 ps 0.5 lw 2 lc rgb 'red' title 'upper branch', "
      << "'-' using " << x << ":" << y << " with points pt 6 ps 2 lc rgb 'blue' title 'critical point'\n"
      << num(curve.critical.K) << "," << num(curve.critical.mu) << "\ne\n";
    out.plot("neutral_curve.png", g.str());
  }
  return 0;
}

}  // namespace

SceneKind wavenumber_curve_scene() {
  return {"wavenumber_curve",
          "the neutral curve in (wavenumber, solve_for) at fixed other parameters by bordered arclength continuation "
          "in the wavenumber, through folds, and its critical point (neutral_curve.csv, critical.json, summary.json, "
          "neutral_curve.png)",
          curve_keys, check_curve, run_curve};
}

}  // namespace nc
