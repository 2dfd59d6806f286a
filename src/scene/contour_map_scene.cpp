// Scene contour_map: the growth rate on a grid of two named axes by brute force (full spectra
// at every point): two parameters (or a derived column such as granular flow's d/Delta), the
// dominant mode over a K grid, the paper's own way of drawing figure 6; or a parameter and the
// wavenumber, the least stable mode at each K (plane Poiseuille flow's (alpha, Re) plane).
// Slow; it is the independent check of the traced neutral curve. Uses every core asked for;
// progress on a terminal, quiet otherwise.
#include <unistd.h>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "kinds.hpp"
#include "neutral/core/parallel_cases.hpp"
#include "neutral/neutral/growth_map.hpp"

namespace nc {
namespace {

// The names an axis may take: a user-set parameter, a derived column (1/parameter, sampled
// evenly in itself) or the wavenumber.
std::vector<std::string> axis_choices(const PdeProblem& problem) {
  std::vector<std::string> out;
  for (const auto& p : problem.parameters())
    if (p.user_set()) out.push_back(p.name);
  for (const auto& d : presentation_of(problem).derived) out.push_back(d.name);
  out.push_back(presentation_of(problem).wavenumber);
  return out;
}

KeySpec axis_key(const PdeProblem& problem, const std::string& path, const std::string& default_text, const std::string& help) {
  KeySpec k{path, KeyType::String};
  k.choices = axis_choices(problem);
  k.choice_noun = "a parameter, derived column or the wavenumber of problem " + problem.name();
  if (std::find(k.choices.begin(), k.choices.end(), default_text) != k.choices.end()) k.default_text = default_text;
  k.help = help;
  return k;
}

std::vector<KeySpec> map_keys(const PdeProblem& problem) {
  const Presentation& show = presentation_of(problem);
  KeySpec x0{"map.x_min", KeyType::Number}, x1{"map.x_max", KeyType::Number}, y0{"map.y_min", KeyType::Number},
      y1{"map.y_max", KeyType::Number};
  x0.help = "first value of the x axis";
  x1.help = "last value of the x axis";
  y0.help = "first value of the y axis";
  y1.help = "last value of the y axis";
  return {axis_key(problem, "map.x", show.map_x, "the abscissa: a parameter, a derived column or the wavenumber"),
          x0, x1, integer_key("map.n_x", "12", 2, 10000, "values of the x axis (evenly spaced)"),
          axis_key(problem, "map.y", show.map_y, "the ordinate: a parameter, a derived column or the wavenumber"),
          y0, y1, integer_key("map.n_y", "9", 2, 10000, "values of the y axis (evenly spaced)"),
          positive_key("map.K_min", "0.01", "smallest K (when no axis is the wavenumber)"),
          positive_key("map.K_max", "8", "largest K (when no axis is the wavenumber)"),
          integer_key("map.n_K", "20", 5, 10000, "wavenumbers per point (geometric), over which the dominant growth is taken"),
          integer_key("map.threads", "(--threads)", 1, 10000, "worker threads of this process, in place of --threads (under mpirun: rank 0's)")};
}

// One axis of the map, resolved from its name: the engine's axis (growth_map.hpp) and the
// key and name the scene gave it.
struct Axis : MapAxis {
  std::string key, name;
};

Axis read_axis(const SceneInput& in, const std::string& a) {
  const auto& f = in.file;
  Axis ax;
  ax.key = "map." + a;
  ax.name = f.string(ax.key);
  ax.lo = f.number(ax.key + "_min");
  ax.hi = f.number(ax.key + "_max");
  ax.n = f.integer("map.n_" + a);
  for (const auto& d : presentation_of(*in.problem).derived)
    if (d.name == ax.name) ax.param = in.problem->param_index(d.parameter), ax.reciprocal = true;
  if (!ax.reciprocal && ax.name != presentation_of(*in.problem).wavenumber) ax.param = in.problem->param_index(ax.name);
  ax.column = ax.param < 0 ? ax.name : in.problem->parameters()[ax.param].name;
  return ax;
}

bool wavenumber_axis(const Axis& x, const Axis& y) { return x.param < 0 || y.param < 0; }

void check_contour_map(const SceneInput& in) {
  if (in.cases.size() != 1) in.file.fail("", "a contour map takes single parameter values");
  const Axis x = read_axis(in, "x"), y = read_axis(in, "y");
  if (x.param == y.param)
    in.file.fail("map.y", "'map.y' = " + y.name + " sets what 'map.x' = " + x.name + " sets; the axes need two different quantities");
  const auto params = in.problem->parameters();
  for (const Axis* ax : {&x, &y}) {
    for (const std::string end : {"_min", "_max"}) {
      const std::string key = ax->key + end;
      const double v = in.file.number(key);
      if (ax->param < 0) {
        if (!(v > 0)) in.file.fail(key, "'" + key + "' breaks the rule " + ax->name + " > 0");
        continue;
      }
      const ParamInfo& info = params[ax->param];
      if (ax->reciprocal && !(v > 0)) in.file.fail(key, "'" + key + "' breaks the rule " + ax->name + " > 0");
      if (!info.range.contains(ax->parameter(v)))
        in.file.fail(key, "'" + key + "' = " + num(v) + " puts " + info.name + " outside its range (" + info.range.describe(info.name) + ")");
    }
  }
  if (wavenumber_axis(x, y))
    for (const char* key : {"map.K_min", "map.K_max", "map.n_K"})
      if (in.file.find(key))
        in.file.fail(key, std::string("'") + key + "' is for a map whose axes are parameters; here an axis is the wavenumber");
}

int run_contour_map(const SceneInput& in, const OutputDir& out, std::ostream& log) {
  const auto& f = in.file;
  const Axis x = read_axis(in, "x"), y = read_axis(in, "y");
  const bool at_K = wavenumber_axis(x, y);
  const int nk = f.integer("map.n_K");
  const int threads = f.find("map.threads") ? f.integer("map.threads") : 0;
  const double k0 = f.number("map.K_min"), k1 = f.number("map.K_max");
  std::vector<double> Ks;
  for (int k = 0; k < nk; ++k) Ks.push_back(k0 * std::pow(k1 / k0, static_cast<double>(k) / (nk - 1)));
  const Grid grid = in.grid.make();
  size_t done = 0;  // the done calls come one at a time
  const bool tty = isatty(STDERR_FILENO);
  CaseOptions co;
  co.threads = threads;  // 0: --threads
  co.done = [&](size_t, const std::string&) {
    if (tty) std::clog << "\r  contour map: " << ++done << "/" << static_cast<size_t>(x.n) * y.n << " points" << std::flush;
  };
  const std::vector<MapCell> cells = growth_map(*in.problem, grid, in.cases[0].p, x, y, Ks, co);
  if (tty) std::clog << "\n";
  auto point = [&](const MapCell& c, double& K) { return map_point(in.cases[0].p, x, y, c, K); };

  // Columns: what each axis sets (a parameter, or the wavenumber), the problem's derived
  // columns, then the mode; its wavenumber only where it is not an axis.
  std::ostringstream csv, dat;
  double K_unused = 0;
  const auto derived_names = derived_values(*in.problem, point(cells[0], K_unused).data());
  csv << x.column << "," << y.column;
  for (const auto& d : derived_names) csv << "," << d.first;
  csv << ",growth" << (at_K ? "" : "," + presentation_of(*in.problem).wavenumber) << ",symmetry,error,growth_error\n";
  double largest_error = 0;
  int unstable = 0;
  for (int j = 0; j < y.n; ++j) {
    for (int i = 0; i < x.n; ++i) {
      const MapCell& c = cells[j * x.n + i];
      double K = 0;
      const std::vector<double> p = point(c, K);
      csv << num(c.x) << "," << num(c.y);
      for (const auto& d : derived_values(*in.problem, p.data())) csv << "," << num(d.second);
      csv << "," << num(c.growth);
      if (!at_K) csv << "," << num(c.K);
      csv << "," << c.symmetry << "," << num(c.error_estimate) << "," << num(c.growth_error) << "\n";
      largest_error = std::max(largest_error, c.error_estimate);
      dat << num(x.parameter(c.x)) << " " << num(y.parameter(c.y)) << " " << num(c.growth) << "\n";
      unstable += c.growth > 0;
    }
    dat << "\n";
  }
  out.write("contour_map.csv", csv.str());
  nlohmann::json j;
  j["points"] = cells.size();
  j["unstable"] = unstable;
  j["N"] = in.grid.N;
  if (!at_K) j["n_K"] = nk;
  j["error"] = largest_error;
  out.write_json("summary.json", j);
  log << "contour map: " << cells.size() << " points, " << unstable << " unstable (" << grid.describe();
  if (at_K)
    log << ")\n";
  else
    log << ", " << nk << " K per point)\n";
  if (in.plot) {
    out.write("contour_map.dat", dat.str());
    std::ostringstream g;
    g << "set terminal pngcairo noenhanced size 800,560 font 'Sans,10'\nset output OUT\n"
      << "set view map\nunset surface\nset contour base\nset cntrparam levels incremental 0,0.1,3\n"
      << "set xlabel '" << x.name << "'\nset ylabel '" << y.name << "'\nset key outside right\n"
      << "set title '" << (at_K ? "growth rate of the least stable mode" : "dominant growth rate")
      << " Re(Omega) by brute force (contours from 0, step 0.1)'\n"
      << "splot 'contour_map.dat' using 1:2:3 with lines lw 1.5 title ''\n";
    out.plot("contour_map.png", g.str());
  }
  return 0;
}

}  // namespace

SceneKind contour_map_scene() {
  return {"contour_map",
          "growth rate on a grid of two parameters (the dominant mode over K) or of a parameter and the wavenumber "
          "(the least stable mode), by brute force (contour_map.csv, summary.json, contour_map.png); figure 6 the "
          "paper's way, the (alpha, Re) plane of plane Poiseuille flow",
          map_keys, check_contour_map, run_contour_map,
          [](const SceneFile& f) { return static_cast<double>(f.integer("map.n_x")) * f.integer("map.n_y"); }, nullptr, true};
}

}  // namespace nc
