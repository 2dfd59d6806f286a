// Scene critical_point: the neutral point with optimal wavenumber of one branch, by Newton on
// the bordered system (omega, K, mu), for any registered problem: critical.json under the
// problem's own names (Re, alpha, c for plane Poiseuille flow).
#include <iomanip>
#include <ostream>

#include <nlohmann/json.hpp>

#include "kinds.hpp"
#include "neutral/neutral/neutral_system.hpp"

namespace nc {
namespace {

std::vector<KeySpec> critical_keys(const PdeProblem& problem) {
  const KeySpec mu =
      parameter_key(problem, "critical.solve_for", "", "the parameter to solve for (its scene value is the starting guess)");
  const KeySpec k = positive_key("critical.K", "", "starting guess of the wavenumber");
  KeySpec s{"critical.symmetry", KeyType::String};
  s.choices = {"S", "A", "either"};
  s.default_text = "either";
  s.help = "the symmetry class of the branch (either: the least stable at the guess)";
  return {mu, k, s};
}

void check_critical_point(const SceneInput& in) {
  check_parameter_key(in, "critical.solve_for");
  if (in.cases.size() != 1) in.file.fail("", "a critical_point scene takes single parameter values");
}

int run_critical_point(const SceneInput& in, const OutputDir& out, std::ostream& log) {
  const auto& f = in.file;
  const int imu = in.problem->param_index(f.string("critical.solve_for", ""));
  const double K = f.number("critical.K", 1.0);
  const std::string cls = f.string("critical.symmetry", "either");
  if (in.cases.size() != 1) f.fail("", "a critical_point scene takes single parameter values");
  const Grid grid = in.grid.make();
  const std::vector<double>& p = in.cases[0].p;
  const Symmetry only = cls == "A" ? Symmetry::Antisymmetric : Symmetry::Symmetric;
  const NeutralPoint np = solve_critical_point(*in.problem, grid, p, imu, K, cls == "either" ? nullptr : &only);
  if (!np.converged) throw SolveError("critical point: " + np.message);
  const auto params = in.problem->parameters();
  out.write_json("critical.json", critical_point_json(*in.problem, grid, np, imu));
  log << std::setprecision(9) << "critical point (" << in.problem->name() << ", " << grid.describe()
      << "): " << params[imu].name << " = " << np.mu << ", " << in.problem->wavenumber_name() << " = " << np.K << ", "
      << in.problem->speed_name() << " = " << np.speed() << ", class " << symmetry_code(np.symmetry) << ", "
      << np.residuals.size() - 1 << " Newton steps\n";
  return 0;
}

}  // namespace

nlohmann::json critical_point_json(const PdeProblem& problem, const Grid& grid, const NeutralPoint& np, int mu) {
  const auto params = problem.parameters();
  nlohmann::json j;
  j[params[mu].name] = np.mu;
  j[problem.wavenumber_name()] = np.K;
  j[problem.speed_name()] = np.speed();
  j["frequency"] = np.omega;
  j["symmetry"] = std::string(1, symmetry_code(np.symmetry));
  j["N"] = grid.N;
  j["newton_residuals"] = np.residuals;
  for (size_t k = 0; k < params.size(); ++k)
    if (static_cast<int>(k) != mu && params[k].user_set()) j[params[k].name] = np.p[k];
  return j;
}

SceneKind critical_point_scene() {
  return {"critical_point", "the neutral point with optimal wavenumber by the bordered system (critical.json)",
          critical_keys, check_critical_point, run_critical_point};
}

}  // namespace nc
