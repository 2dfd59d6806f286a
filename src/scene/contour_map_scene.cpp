// Scene contour_map: the dominant growth rate on a (along, 1/mu) grid by brute force (full
// spectra over K at every point), the paper's own way of drawing figure 6. Slow; it is the
// independent check of the traced neutral curve. Uses every core asked for; progress on a
// terminal, quiet otherwise.
#include <unistd.h>

#include <cstdint>
#include <iomanip>
#include <iostream>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "kinds.hpp"
#include "neutral/core/parallel_cases.hpp"
#include "neutral/neutral/brute_force.hpp"

namespace nc {
namespace {

std::vector<KeySpec> map_keys(const PdeProblem&) {
  return {positive_key("map.nubar_min", "0.05", "smallest nubar"), positive_key("map.nubar_max", "0.6", "largest nubar"),
          integer_key("map.n_nubar", "12", 2, 10000, "nubar values"), positive_key("map.d_min", "0.01", "smallest d/Delta (widest channel)"),
          positive_key("map.d_max", "0.09", "largest d/Delta"), integer_key("map.n_d", "9", 2, 10000, "d/Delta values"),
          positive_key("map.K_min", "0.01", "smallest K"), positive_key("map.K_max", "8", "largest K"),
          integer_key("map.n_K", "20", 5, 10000, "wavenumbers per point (geometric)"),
          integer_key("map.threads", "(--threads)", 1, 10000, "worker threads of this process, in place of --threads (under mpirun: rank 0's)")};
}

void check_contour_map(const SceneInput& in) {
  for (const char* name : {"nubar", "width"}) {
    bool found = false;
    for (const auto& p : in.problem->parameters()) found = found || p.name == name;
    if (!found) in.file.fail("problem", "a contour map needs a problem with parameters nubar and width");
  }
  if (in.cases.size() != 1) in.file.fail("", "a contour map takes single parameter values");
}

int run_contour_map(const SceneInput& in, const OutputDir& out, std::ostream& log) {
  const auto& f = in.file;
  const double a0 = f.number("map.nubar_min", 0.05), a1 = f.number("map.nubar_max", 0.6);
  const double d0 = f.number("map.d_min", 0.01), d1 = f.number("map.d_max", 0.09);
  const int na = f.integer("map.n_nubar", 12), nd = f.integer("map.n_d", 9), nk = f.integer("map.n_K", 20);
  const int threads = f.find("map.threads") ? f.integer("map.threads", 1) : 0;
  const double k0 = f.number("map.K_min", 0.01), k1 = f.number("map.K_max", 8);
  std::vector<double> Ks;
  for (int k = 0; k < nk; ++k) Ks.push_back(k0 * std::pow(k1 / k0, static_cast<double>(k) / (nk - 1)));
  const int inub = in.problem->param_index("nubar"), iw = in.problem->param_index("width");
  if (in.cases.size() != 1) f.fail("", "a contour map takes single parameter values");
  const Grid grid = in.grid.make();

  // error: the dominant eigenvalue's relative error estimate (check grid and other wall rows,
  // dispersion.hpp); growth_error = error |Omega|, absolute (the growth crosses zero).
  struct Cell { double nubar, width, growth = 0, K = 0, error_estimate = 0, growth_error = 0; char symmetry = '-'; };
  std::vector<Cell> cells;
  for (int j = 0; j < nd; ++j)
    for (int i = 0; i < na; ++i) {
      Cell c;
      c.nubar = a0 + (a1 - a0) * i / (na - 1);
      c.width = 1.0 / (d0 + (d1 - d0) * j / (nd - 1));
      cells.push_back(c);
    }
  // Every point a case (parallel_cases.hpp), its result as CBOR (doubles bit for bit).
  size_t done = 0;  // the done calls come one at a time
  const bool tty = isatty(STDERR_FILENO);
  CaseOptions co;
  co.threads = threads;  // 0: --threads
  co.done = [&](size_t, const std::string&) {
    if (tty) std::clog << "\r  contour map: " << ++done << "/" << cells.size() << " points" << std::flush;
  };
  const std::vector<std::string> results = run_cases(
      cells.size(),
      [&](size_t k) {
        std::vector<double> p = in.cases[0].p;
        p[inub] = cells[k].nubar;
        p[iw] = cells[k].width;
        DominantGrowth d;
        try {
          d = dominant_growth(*in.problem, grid, p, Ks);
        } catch (const std::exception& e) {
          throw SolveError("contour map at nubar = " + num(cells[k].nubar) + ", width = " + num(cells[k].width) + ": " + e.what());
        }
        const nlohmann::json j{d.mode.growth(), d.mode.K, std::string(1, symmetry_code(d.mode.symmetry)), d.mode.error,
                               d.mode.error * std::abs(d.mode.omega)};
        const std::vector<std::uint8_t> b = nlohmann::json::to_cbor(j);
        return std::string(b.begin(), b.end());
      },
      co);
  if (tty) std::clog << "\n";
  for (size_t k = 0; k < cells.size(); ++k) {
    const nlohmann::json j = nlohmann::json::from_cbor(results[k]);
    cells[k].growth = j[0].get<double>();
    cells[k].K = j[1].get<double>();
    cells[k].symmetry = j[2].get<std::string>()[0];
    cells[k].error_estimate = j[3].get<double>();
    cells[k].growth_error = j[4].get<double>();
  }

  std::ostringstream csv, dat;
  csv << "nubar,width,d_over_delta,growth,K,symmetry,error,growth_error\n";
  double largest_error = 0;
  int unstable = 0;
  for (int j = 0; j < nd; ++j) {
    for (int i = 0; i < na; ++i) {
      const Cell& c = cells[j * na + i];
      csv << num(c.nubar) << "," << num(c.width) << "," << num(1.0 / c.width) << "," << num(c.growth) << "," << num(c.K)
          << "," << c.symmetry << "," << num(c.error_estimate) << "," << num(c.growth_error) << "\n";
      largest_error = std::max(largest_error, c.error_estimate);
      dat << num(c.nubar) << " " << num(1.0 / c.width) << " " << num(c.growth) << "\n";
      unstable += c.growth > 0;
    }
    dat << "\n";
  }
  out.write("contour_map.csv", csv.str());
  nlohmann::json j;
  j["points"] = cells.size();
  j["unstable"] = unstable;
  j["N"] = in.grid.N;
  j["n_K"] = nk;
  j["error"] = largest_error;
  out.write_json("summary.json", j);
  log << "contour map: " << cells.size() << " points, " << unstable << " unstable (" << grid.describe() << ", " << nk
      << " K per point)\n";
  if (in.plot) {
    out.write("contour_map.dat", dat.str());
    std::ostringstream g;
    g << "set terminal pngcairo noenhanced size 800,560 font 'Sans,10'\nset output OUT\n"
      << "set view map\nunset surface\nset contour base\nset cntrparam levels incremental 0,0.1,3\n"
      << "set xlabel 'nubar'\nset ylabel 'd/Delta'\nset key outside right\n"
      << "set title 'dominant growth rate Re(Omega) by brute force (contours from 0, step 0.1)'\n"
      << "splot 'contour_map.dat' using 1:2:3 with lines lw 1.5 title ''\n";
    out.plot("contour_map.png", g.str());
  }
  return 0;
}

}  // namespace

SceneKind contour_map_scene() {
  return {"contour_map",
          "dominant growth rate on a (nubar, d/Delta) grid by brute force (contour_map.csv, summary.json, "
          "contour_map.png); figure 6 the paper's way",
          map_keys, check_contour_map, run_contour_map,
          [](const SceneFile& f) { return static_cast<double>(f.integer("map.n_nubar", 12)) * f.integer("map.n_d", 9); }, true};
}

}  // namespace nc
