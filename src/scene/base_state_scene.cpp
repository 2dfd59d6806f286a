// Scene base_state: the fully developed profiles at one or more parameter points
// (figures 2-4 of Wang, Jackson & Sundaresan 1997).
#include <algorithm>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "kinds.hpp"
#include "neutral/base/base_state.hpp"
#include "neutral/stability/stability_point.hpp"

namespace nc {
namespace {

std::string case_title(const SceneInput& in, const Case& c) {
  std::ostringstream o;
  const auto params = in.problem->parameters();
  for (size_t k = 0; k < params.size(); ++k) {
    if (params[k].role != ParamRole::State) continue;
    o << (o.tellp() ? ", " : "") << params[k].name << " = " << c.p[k];
  }
  return o.str();
}

// Columns of varying parameters, then Y, then the problem's profile fields.
std::string profile_header(const SceneInput& in) {
  std::string h;
  for (const auto& n : in.varying_names) h += n + ",";
  h += "Y";
  const auto fields = in.problem->fields();
  for (int f : profile_field_indices(*in.problem)) h += "," + fields[f].name;
  for (int f : profile_field_indices(*in.problem)) h += "," + fields[f].name + "_error";
  return h + "\n";
}

std::string profile_plot(const SceneInput& in) {
  const auto fields = in.problem->fields();
  const auto pf = profile_field_indices(*in.problem);
  const int lead = static_cast<int>(in.varying_names.size());
  std::ostringstream g;
  g << "set terminal pngcairo noenhanced size " << 420 * pf.size() << ",420 font 'Sans,10'\nset output OUT\n"
    << "set datafile separator ','\nset key top left\nset grid\n"
    << "set multiplot layout 1," << pf.size() << " title '" << in.problem->name() << ": " << case_title(in, in.cases[0])
    << "'\n";
  const char* dash[] = {"1", "3", "2", "4", "5"};
  for (size_t j = 0; j < pf.size(); ++j) {
    g << "set xlabel 'Y'\nset ylabel '" << fields[pf[j]].name << "'\nplot ";
    for (size_t c = 0; c < in.cases.size(); ++c) {
      std::string cond = "1";
      for (int v = 0; v < lead; ++v) cond += " && abs($" + std::to_string(v + 1) + " - (" + num(in.cases[c].varying[v].second) + ")) < 1e-12";
      g << (c ? ", " : "") << "'profile.csv' every ::1 using ($" << lead + 1 << "):((" << cond << ") ? $"
        << lead + 2 + static_cast<int>(j) << " : NaN) with lines lw 2 dt " << dash[c % 5] << " lc rgb 'black' title '"
        << (in.cases[c].varying.empty() ? fields[pf[j]].name : in.cases[c].label()) << "'";
    }
    g << "\n";
  }
  g << "unset multiplot\n";
  return g.str();
}

int run_base_state(const SceneInput& in, const OutputDir& out, std::ostream& log) {
  const auto params = in.problem->parameters();
  const double tolerance = read_tolerance(in);
  std::ostringstream csv;
  csv << std::setprecision(10) << profile_header(in);
  nlohmann::json cases = nlohmann::json::array();
  double largest_error = 0;
  for (const auto& c : in.cases) {
    // The scene's N, raised until the error estimates meet discretization.tolerance (if set).
    std::unique_ptr<BaseSystem> system;
    BaseState st;
    std::vector<double> errors;
    std::unique_ptr<BaseSystem> check;
    BaseState check_state;
    double worst = 0;
    std::string worst_name;
    GridSpec spec = in.grid;
    const std::vector<int> ladder = tolerance_ladder(in.grid.N, 1000, tolerance);
    for (int N : ladder) {
      spec.N = N;
      system = std::make_unique<BaseSystem>(*in.problem, spec.make());
      st = solve_base_state(*system, c.p);
      check = std::make_unique<BaseSystem>(*in.problem, check_grid(system->grid()));
      errors = summary_errors(*system, st, *check, &check_state);
      const auto names = summarize(*system, st);
      worst = 0;
      for (size_t k = 0; k < errors.size(); ++k)
        if (errors[k] > worst) worst = errors[k], worst_name = names[k].first;
      if (tolerance == 0 || worst <= tolerance) break;
      if (N == ladder.back())
        throw SolveError(tolerance_not_met(in, c.varying.empty() ? std::string() : c.label(), worst, N, worst_name));
    }
    const auto q = nodal_fields(*system, st);
    // Each profile value's error estimate: the check grid's field at the node, the difference
    // times error_factor, relative to the field's largest magnitude (a profile passes through
    // zero, where a pointwise relative error means nothing), at least the round-off floor.
    const auto qc = nodal_fields(*check, check_state);
    const Grid& g = system->grid();
    std::vector<Eigen::VectorXd> fc;
    std::vector<double> scale;
    for (int f : profile_field_indices(*in.problem)) {
      fc.push_back(Eigen::Map<const Eigen::VectorXd>(qc[f].data(), qc[f].size()));
      scale.push_back(std::max(fc.back().cwiseAbs().maxCoeff(), 1e-300));
    }
    for (int i = 0; i < g.n_nodes(); ++i) {
      for (const auto& v : c.varying) csv << num(v.second) << ",";
      csv << num(system->grid().y(i));
      for (int f : profile_field_indices(*in.problem)) csv << "," << num(q[f][i]);
      for (size_t k = 0; k < fc.size(); ++k) {
        const double d = q[profile_field_indices(*in.problem)[k]][i] - interpolate(check->grid(), fc[k], g.y(i));
        csv << "," << num(std::max(error_factor(g) * std::abs(d) / scale[k], base_state_floor(g)));
      }
      csv << "\n";
    }
    const auto summary = summarize(*system, st);
    nlohmann::json j;
    for (size_t k = 0; k < params.size(); ++k) j[params[k].name] = st.p[k];
    for (const auto& [name, value] : summary) j[name] = value;
    j["N"] = system->grid().N;
    j["method"] = in.grid.method == Method::Chebyshev ? "chebyshev" : "fd";
    j["residual"] = st.residual;
    j["newton_iterations"] = st.newton.iterations;
    // Relative error estimates (issue 10, item 1): against the check grid 1.5 N.
    for (size_t k = 0; k < summary.size(); ++k) j[summary[k].first + "_error"] = errors[k];
    j["error"] = worst;
    j["N_check"] = check_resolution(system->grid().N);
    if (tolerance > 0) j["tolerance"] = tolerance;
    largest_error = std::max(largest_error, worst);
    cases.push_back(j);
    log << (c.varying.empty() ? std::string("base state") : c.label()) << ":";
    for (const auto& [name, value] : summary) log << " " << name << " = " << std::setprecision(6) << value;
    log << "  (" << system->grid().describe() << ", residual " << std::setprecision(2) << st.residual
        << ", relative error <= " << worst << ")\n";
  }
  nlohmann::json summary = cases.size() == 1 ? cases[0] : nlohmann::json::object();
  summary["scene"] = "base_state";
  summary["problem"] = in.problem->name();
  summary["cases"] = cases;
  summary["error"] = largest_error;
  out.write("profile.csv", csv.str());
  out.write_json("summary.json", summary);
  if (in.plot) out.plot("profile.png", profile_plot(in));
  return 0;
}

}  // namespace

SceneKind base_state_scene() {
  return {"base_state", "fully developed profiles (profile.csv, summary.json, profile.png); figures 2-4",
          [](const PdeProblem&) { return std::vector<KeySpec>{tolerance_key()}; }, nullptr, run_base_state};
}

}  // namespace nc
