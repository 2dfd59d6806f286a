// Scene contour_map: the dominant growth rate on a (along, 1/mu) grid by brute force (full
// spectra over K at every point), the paper's own way of drawing figure 6. Slow; it is the
// independent check of the traced neutral curve. Uses every core asked for; progress on a
// terminal, quiet otherwise.
#include <unistd.h>

#include <atomic>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <ostream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "kinds.hpp"
#include "neutral/neutral/brute_force.hpp"

namespace nc {
namespace {

std::vector<KeySpec> map_keys(const PdeProblem&) {
  return {positive_key("map.nubar_min", "0.05", "smallest nubar"), positive_key("map.nubar_max", "0.6", "largest nubar"),
          integer_key("map.n_nubar", "12", 2, 10000, "nubar values"), positive_key("map.d_min", "0.01", "smallest d/Delta (widest channel)"),
          positive_key("map.d_max", "0.09", "largest d/Delta"), integer_key("map.n_d", "9", 2, 10000, "d/Delta values"),
          positive_key("map.K_min", "0.01", "smallest K"), positive_key("map.K_max", "8", "largest K"),
          integer_key("map.n_K", "20", 5, 10000, "wavenumbers per point (geometric)"),
          integer_key("map.threads", "2", 1, 10000, "worker threads")};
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
  const int threads = f.integer("map.threads", 2);
  const double k0 = f.number("map.K_min", 0.01), k1 = f.number("map.K_max", 8);
  std::vector<double> Ks;
  for (int k = 0; k < nk; ++k) Ks.push_back(k0 * std::pow(k1 / k0, static_cast<double>(k) / (nk - 1)));
  const int inub = in.problem->param_index("nubar"), iw = in.problem->param_index("width");
  if (in.cases.size() != 1) f.fail("", "a contour map takes single parameter values");
  const Grid grid = in.grid.make();

  // error: the dominant eigenvalue's relative error estimate (check grid and other wall rows,
  // dispersion.hpp); growth_error = error |Omega|, absolute (the growth crosses zero).
  struct Cell { double nubar, width, growth = 0, K = 0, error_estimate = 0, growth_error = 0; char symmetry = '-'; std::string error; };
  std::vector<Cell> cells;
  for (int j = 0; j < nd; ++j)
    for (int i = 0; i < na; ++i) {
      Cell c;
      c.nubar = a0 + (a1 - a0) * i / (na - 1);
      c.width = 1.0 / (d0 + (d1 - d0) * j / (nd - 1));
      cells.push_back(c);
    }
  std::atomic<size_t> next{0}, done{0};
  std::mutex io;
  const bool tty = isatty(STDERR_FILENO);
  auto worker = [&] {
    for (size_t k = next++; k < cells.size(); k = next++) {
      std::vector<double> p = in.cases[0].p;
      p[inub] = cells[k].nubar;
      p[iw] = cells[k].width;
      try {
        const DominantGrowth d = dominant_growth(*in.problem, grid, p, Ks);
        cells[k].growth = d.mode.growth();
        cells[k].K = d.mode.K;
        cells[k].symmetry = symmetry_code(d.mode.symmetry);
        cells[k].error_estimate = d.mode.error;
        cells[k].growth_error = d.mode.error * std::abs(d.mode.omega);
      } catch (const std::exception& e) {
        cells[k].error = e.what();
      }
      const size_t n = ++done;
      if (tty) {
        std::lock_guard<std::mutex> lock(io);
        std::clog << "\r  contour map: " << n << "/" << cells.size() << " points" << std::flush;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (tty) std::clog << "\n";
  for (const auto& c : cells)
    if (!c.error.empty())
      throw SolveError("contour map at nubar = " + num(c.nubar) + ", width = " + num(c.width) + ": " + c.error);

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
          [](const SceneFile& f) { return static_cast<double>(f.integer("map.n_nubar", 12)) * f.integer("map.n_d", 9); }};
}

}  // namespace nc
