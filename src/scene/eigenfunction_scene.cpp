// Scene eigenfunction: the perturbation Re(f(Y) exp(i K X)) of one field f of the least stable
// mode on an (X, Y) grid; for granular flow's density nu, the shaded contour maps of figures 8,
// 10, 12 and 14 of Wang, Jackson & Sundaresan (1997). Each panel is one parameter point and
// wavenumber.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "kinds.hpp"
#include "neutral/stability/stability_point.hpp"

namespace nc {
namespace {

std::vector<KeySpec> eigenfunction_keys(const PdeProblem& problem) {
  KeySpec panels{"panels", KeyType::Table};
  std::string names;
  for (const auto& p : problem.parameters())
    if (p.user_set()) names += p.name + ", ";
  const std::string K = presentation_of(problem).wavenumber;
  panels.help = "entries {" + K + ": wavenumber, and optionally any of " + names + "symmetry: S|A}";
  KeySpec field{"eigenfunction.field", KeyType::String};
  for (const auto& f : problem.fields()) field.choices.push_back(f.name);
  field.choice_noun = "a field of problem " + problem.name();
  field.default_text = presentation_of(problem).eigenfunction_field.empty() ? field.choices.front()
                                                                            : presentation_of(problem).eigenfunction_field;
  field.help = "the field whose perturbation is drawn (the column of eigenfunction.csv)";
  KeySpec nx{"eigenfunction.n_X", KeyType::Integer};
  nx.min = 4;
  nx.max = 2000;
  nx.default_text = "81";
  nx.help = "points along X over two wavelengths";
  KeySpec ny{"eigenfunction.n_Y", KeyType::Integer};
  ny.min = 4;
  ny.max = 2000;
  ny.default_text = "61";
  ny.help = "equally spaced points across the channel";
  return {panels, field, nx, ny};
}

struct Panel {
  std::vector<double> p;
  double K = 0;
  int symmetry = -1;  // -1: the least stable of both classes
  std::string title;
};

std::vector<Panel> read_panels(const SceneInput& in) {
  const auto params = in.problem->parameters();
  // The wavenumber under the problem's name for it (alpha) or the engine's (K).
  const std::string K = presentation_of(*in.problem).wavenumber;
  std::vector<Panel> panels;
  const YAML::Node list = *in.file.find("panels");
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node e = list[i];
    if (!e.IsMap()) in.file.fail_at(e, "each entry of 'panels' is a map such as {" + K + ": 0.68}");
    Panel panel;
    panel.p = in.cases[0].p;
    bool has_k = false;
    std::ostringstream title;
    for (auto it = e.begin(); it != e.end(); ++it) {
      const std::string key = it->first.Scalar();  // load_scene_file refused non-scalar keys
      const YAML::Node v = it->second;
      if (key == "symmetry") {
        const std::string s = v.IsScalar() ? v.as<std::string>() : "";
        if (s != "S" && (s != "A" || !in.problem->mirror_symmetric()))
          in.file.fail_at(v, "'panels[" + std::to_string(i) + "].symmetry' is " +
                                 (in.problem->mirror_symmetric() ? "S or A" : "S (problem " + in.problem->name() + " has no Y -> -Y symmetry: one class)"));
        panel.symmetry = s == "S" ? 0 : 1;
        continue;
      }
      double x;
      if (!v.IsScalar() || !YAML::convert<double>::decode(v, x) || !std::isfinite(x))
        in.file.fail_at(v.IsNull() ? it->first : v, "'panels[" + std::to_string(i) + "]." + key + "' is not a number");
      if (key == "K" || key == K) {
        if (has_k) in.file.fail_at(it->first, "'panels[" + std::to_string(i) + "]' gives the wavenumber twice");
        if (x <= 0) in.file.fail_at(v, "'panels[" + std::to_string(i) + "]." + key + "' breaks the rule " + key + " > 0");
        panel.K = x;
        has_k = true;
        continue;
      }
      int k = -1;
      for (size_t m = 0; m < params.size(); ++m)
        if (params[m].name == key && params[m].user_set()) k = static_cast<int>(m);
      if (k < 0) in.file.fail_at(it->first, "unknown key '" + key + "' in 'panels[" + std::to_string(i) + "]' (" + eigenfunction_keys(*in.problem)[0].help + ")");
      const auto& info = params[k];
      if (!info.range.contains(x)) in.file.fail_at(v, "'panels[" + std::to_string(i) + "]." + key + "' = " + v.Scalar() + " is out of range (" + info.help + ")");
      panel.p[k] = x;
    }
    if (!has_k) in.file.fail_at(e, "'panels[" + std::to_string(i) + "]' needs a wavenumber " + K);
    const auto [name, rule] = in.problem->check_parameters(panel.p.data());
    if (!name.empty()) in.file.fail_at(e, "'panels[" + std::to_string(i) + "]' breaks the rule " + rule);
    for (size_t m = 0; m < params.size(); ++m)
      if (params[m].role == ParamRole::State || params[m].role == ParamRole::Wall) title << params[m].name << "=" << panel.p[m] << " ";
    title << K << "=" << panel.K;
    panel.title = title.str();
    panels.push_back(panel);
  }
  return panels;
}

void check_eigenfunction(const SceneInput& in) {
  if (in.cases.size() != 1) in.file.fail("", "an eigenfunction scene takes single values outside 'panels'; list points as panels");
  read_panels(in);
}

int run_eigenfunction(const SceneInput& in, const OutputDir& out, std::ostream& log) {
  const auto panels = read_panels(in);
  const int nx = in.file.integer("eigenfunction.n_X"), ny = in.file.integer("eigenfunction.n_Y");
  const std::string field = in.file.string("eigenfunction.field");
  const auto fields = in.problem->fields();
  int nu_field = 0;
  for (size_t i = 0; i < fields.size(); ++i)
    if (fields[i].name == field) nu_field = static_cast<int>(i);
  std::ostringstream csv;
  const bool many = panels.size() > 1;
  csv << (many ? "panel," : "") << "X,Y," << field << "\n";
  nlohmann::json modes = nlohmann::json::array();
  double largest_error = 0;
  const std::string kn = presentation_of(*in.problem).wavenumber, cn = presentation_of(*in.problem).speed;
  for (size_t pi = 0; pi < panels.size(); ++pi) {
    const Panel& panel = panels[pi];
    const StabilityPoint point(*in.problem, in.grid.make(), panel.p, true);  // unconfirmed modes kept, flagged
    const Symmetry sym = panel.symmetry == 1 ? Symmetry::Antisymmetric : Symmetry::Symmetric;
    const Mode m = least_stable(point.dispersion(), panel.K, panel.symmetry < 0 ? nullptr : &sym, true);
    const Grid& g = point.system().grid();
    const int n = g.n_nodes();
    Eigen::VectorXcd nu = m.q.segment(nu_field * n, n);
    Eigen::Index imax;
    nu.cwiseAbs().maxCoeff(&imax);
    nu *= std::abs(nu(imax)) / nu(imax) / std::abs(nu(imax));  // max |f| = 1, real and positive there
    const double lambda = 2 * M_PI / panel.K;
    for (int j = 0; j < ny; ++j) {
      const double Y = -0.5 + static_cast<double>(j) / (ny - 1);
      const cd v(interpolate(g, nu.real(), Y), interpolate(g, nu.imag(), Y));
      for (int i = 0; i < nx; ++i) {
        const double X = 2 * lambda * i / (nx - 1);
        csv << (many ? std::to_string(pi) + "," : "") << num(X) << "," << num(Y) << ","
            << num((v * std::exp(cd(0, panel.K * X))).real()) << "\n";
      }
    }
    nlohmann::json j;
    j["panel"] = pi;
    j["title"] = panel.title;
    j[kn] = panel.K;
    j["growth"] = m.growth();
    j[cn] = m.speed();
    j["symmetry"] = std::string(1, symmetry_code(m.symmetry));
    // Relative errors from the check grid's eigenvalue (K is given, so exact): growth and
    // speed to m.error |Omega| absolute.
    const double abs_err = m.error * std::abs(m.omega);
    j["growth_error"] = abs_err / std::max(std::abs(m.growth()), 1e-300);
    j[cn + "_error"] = abs_err / panel.K / std::max(std::abs(m.speed()), 1e-300);
    j["error"] = std::max(j["growth_error"].get<double>(), j[cn + "_error"].get<double>());
    j["confirmed"] = m.confirmed;
    largest_error = std::max(largest_error, j["error"].get<double>());
    if (!m.confirmed)
      log << "warning: panel " << pi << ": the mode is not confirmed by the checks to 1e-4 (error " << std::setprecision(2)
          << m.error << " of |Omega|): increase discretization.N\n";
    modes.push_back(j);
    log << "panel " << pi << " (" << panel.title << "): class " << symmetry_code(m.symmetry) << ", growth "
        << std::setprecision(5) << m.growth() << ", " << cn << " " << m.speed() << "\n";
  }
  out.write("eigenfunction.csv", csv.str());
  nlohmann::json summary;
  summary["panels"] = modes;
  summary["error"] = largest_error;
  out.write_json("modes.json", summary);
  if (in.plot) {
    const int cols = panels.size() > 1 ? 2 : 1, rows = static_cast<int>((panels.size() + cols - 1) / cols);
    std::ostringstream g;
    g << "set terminal pngcairo noenhanced size " << 520 * cols << "," << 300 * rows << " font 'Sans,9'\nset output OUT\n"
      << "set datafile separator ','\nset palette gray negative\nunset colorbox\n"
      << "set xlabel 'x / (2 wavelengths)'\nset ylabel 'Y'\nset xrange [0:1]\nset yrange [-0.5:0.5]\n"
      << "set multiplot layout " << rows << "," << cols << " title 'perturbation Re(" << field << " exp(i" << presentation_of(*in.problem).wavenumber
      << " X)), darker = larger'\n";
    for (size_t pi = 0; pi < panels.size(); ++pi) {
      const double two_lambda = 4 * M_PI / panels[pi].K;
      const std::string xcol = many ? "2" : "1";
      const size_t first = 1 + pi * nx * ny, last = first + nx * ny - 1;  // this panel's rows
      g << "set title '(" << static_cast<char>('a' + pi) << ") " << panels[pi].title << ", "
        << modes[pi]["symmetry"].get<std::string>() << "'\n"
        << "plot 'eigenfunction.csv' every ::" << first << "::" << last << " using ($" << xcol << "/" << two_lambda
        << "):" << (many ? 3 : 2) << ":" << (many ? 4 : 3) << " with image notitle\n";
    }
    g << "unset multiplot\n";
    out.plot("eigenfunction.png", g.str());
  }
  return 0;
}

}  // namespace

SceneKind eigenfunction_scene() {
  return {"eigenfunction",
          "the perturbation of one field (eigenfunction.field; granular flow: the density nu) of the least stable mode "
          "on an (X, Y) grid (eigenfunction.csv, modes.json, eigenfunction.png); figures 8, 10, 12, 14",
          eigenfunction_keys, check_eigenfunction, run_eigenfunction};
}

}  // namespace nc
