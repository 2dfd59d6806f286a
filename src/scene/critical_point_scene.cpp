// Scene critical_point: the neutral point with optimal wavenumber of one branch, by Newton on
// the bordered system (omega, K, mu), for any registered problem: critical.json under the
// problem's own names (Re, alpha, c for plane Poiseuille flow).
#include <iomanip>
#include <ostream>

#include <nlohmann/json.hpp>

#include "kinds.hpp"
#include "neutral/neutral/neutral_errors.hpp"
#include "neutral/neutral/boundary_gradient.hpp"
#include "neutral/neutral/neutral_system.hpp"

namespace nc {
namespace {

std::vector<KeySpec> critical_keys(const PdeProblem& problem) {
  const KeySpec mu =
      parameter_key(problem, "critical.solve_for", "", "the parameter to solve for (its scene value is the starting guess)");
  const KeySpec k = positive_key("critical.K", "", "starting guess of the wavenumber");
  const KeySpec s = symmetry_key(problem, "critical.symmetry", "the symmetry class of the branch (either: the least stable at the guess)");
  return {mu, k, s, tolerance_key()};
}

void check_critical_point(const SceneInput& in) {
  check_parameter_key(in, "critical.solve_for");
  if (in.cases.size() != 1) in.file.fail("", "a critical_point scene takes single parameter values");
}

int run_critical_point(const SceneInput& in, const OutputDir& out, std::ostream& log) {
  const auto& f = in.file;
  const int imu = in.problem->param_index(f.string("critical.solve_for"));
  const double K = f.number("critical.K");
  const std::string cls = f.string("critical.symmetry");
  if (in.cases.size() != 1) f.fail("", "a critical_point scene takes single parameter values");
  const std::vector<double>& p = in.cases[0].p;
  const Symmetry only = cls == "A" ? Symmetry::Antisymmetric : Symmetry::Symmetric;
  // The scene's N, raised by factors of 1.5 to 300 until the estimates meet
  // discretization.tolerance (if set); each point re-converged on its check grid (issue 10).
  const double tolerance = read_tolerance(in);
  GridSpec spec = in.grid;
  Grid grid;
  NeutralPoint np;
  PointErrors err;
  const std::vector<int> ladder = tolerance_ladder(in.grid.N, 300, tolerance);
  for (int N : ladder) {
    spec.N = N;
    grid = spec.make();
    // With a tolerance, a grid too coarse to start from (no resolved mode at the guess, or no
    // convergence) is one more reason to raise N, until the last.
    const bool raise = tolerance > 0 && N != ladder.back();
    try {
      np = solve_critical_point(*in.problem, grid, p, imu, K, cls == "either" ? nullptr : &only);
      if (!np.converged) throw SolveError("critical point (" + grid.describe() + "): " + np.message);
      err = estimate_point_errors(*in.problem, grid, np, imu);
    } catch (const std::exception& e) {
      if (!raise) throw;
      log << "discretization.tolerance = " << tolerance << ": N = " << N << " fails (" << e.what() << "), raising N\n";
      continue;
    }
    if (tolerance == 0 || err.largest() <= tolerance) break;
    if (!raise) throw SolveError(tolerance_not_met(in, "", err.largest(), N, "the critical point"));
    log << "discretization.tolerance = " << tolerance << ": N = " << N << " reaches " << std::setprecision(2) << err.largest()
        << ", raising N\n";
  }
  const auto params = in.problem->parameters();
  nlohmann::json j = critical_point_json(*in.problem, grid, np, imu);
  add_point_errors(j, *in.problem, err, imu);
  if (tolerance > 0) j["tolerance"] = tolerance;
  // The critical point's gradient in every material and wall parameter but mu itself
  // (boundary_gradient.hpp): keys d<mu>_d<p>, appended. Plane Poiseuille flow has none.
  std::vector<int> gp;
  for (int k : gradient_parameters(*in.problem))
    if (k != imu) gp.push_back(k);
  if (!gp.empty()) {
    const BoundaryGradient g = critical_point_gradient(*in.problem, grid, np, imu, gp);
    if (!g.converged) throw SolveError("critical point gradient: " + g.message);
    for (size_t i = 0; i < gp.size(); ++i) j["d" + params[imu].name + "_d" + params[gp[i]].name] = g.dmu_dp[i];
  }
  out.write_json("critical.json", j);
  log << std::setprecision(9) << "critical point (" << in.problem->name() << ", " << grid.describe()
      << "): " << params[imu].name << " = " << np.mu << ", " << presentation_of(*in.problem).wavenumber << " = " << np.K << ", "
      << presentation_of(*in.problem).speed << " = " << np.speed() << ", class " << symmetry_code(np.symmetry) << ", "
      << np.residuals.size() - 1 << " Newton steps; relative error <= " << std::setprecision(2) << err.largest() << " (check grid N = "
      << err.check_N << ")\n";
  return 0;
}

}  // namespace

nlohmann::json critical_point_json(const PdeProblem& problem, const Grid& grid, const NeutralPoint& np, int mu) {
  const auto params = problem.parameters();
  nlohmann::json j;
  j[params[mu].name] = np.mu;
  j[presentation_of(problem).wavenumber] = np.K;
  j[presentation_of(problem).speed] = np.speed();
  j["frequency"] = np.omega;
  j["symmetry"] = std::string(1, symmetry_code(np.symmetry));
  j["N"] = grid.N;
  j["newton_residuals"] = np.residuals;
  for (size_t k = 0; k < params.size(); ++k)
    if (static_cast<int>(k) != mu && params[k].user_set()) j[params[k].name] = np.p[k];
  return j;
}

void add_point_errors(nlohmann::json& j, const PdeProblem& problem, const PointErrors& e, int mu) {
  j[problem.parameters()[mu].name + "_error"] = e.mu;
  j[presentation_of(problem).wavenumber + "_error"] = e.K;
  j[presentation_of(problem).speed + "_error"] = e.speed;
  j["frequency_error"] = e.omega;
  j["error"] = e.largest();
  j["N_check"] = e.check_N;
}

SceneKind critical_point_scene() {
  return {"critical_point", "the neutral point with optimal wavenumber by the bordered system (critical.json)",
          critical_keys, check_critical_point, run_critical_point};
}

}  // namespace nc
