// Scene dispersion: growth rate and phase speed of the least stable modes of each symmetry
// class against the wavenumber K, and the dominant mode refined in K (figures 7, 9 and 11 of
// Wang, Jackson & Sundaresan 1997).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "kinds.hpp"
#include "neutral/stability/dispersion_scan.hpp"

namespace nc {
namespace {

std::vector<KeySpec> dispersion_keys(const PdeProblem&) {
  return {positive_key("dispersion.K_min", "0.05", "smallest wavenumber K (K = 0 is the trivial mass mode)"),
          positive_key("dispersion.K_max", "5", "largest wavenumber K"),
          integer_key("dispersion.n_K", "100", 3, 10000, "number of equally spaced K from K_min to K_max"),
          integer_key("dispersion.modes", "3", 1, 50, "least stable modes written per class and K"), tolerance_key()};
}

void check_dispersion(const SceneInput& in) {
  if (in.file.number("dispersion.K_max") <= in.file.number("dispersion.K_min"))
    in.file.fail("dispersion.K_max", "'dispersion.K_max' must exceed 'dispersion.K_min'");
}

// The scene on `grid`; returns the largest error estimate of the dominant modes and writes the
// files only if it meets `tolerance` (0: always). A dominant mode not resolved to the sign of
// its growth is refused (SolveError) unless `raise` (a finer N is still to come): then HUGE_VAL.
double dispersion_on(const SceneInput& in, const Grid& grid, double tolerance, bool raise, const OutputDir& out,
                     std::ostream& log) {
  const double kmin = in.file.number("dispersion.K_min"), kmax = in.file.number("dispersion.K_max");
  const int nk = in.file.integer("dispersion.n_K"), nmodes = in.file.integer("dispersion.modes");
  // The wavenumber and the speed under the problem's names (granular flow: K, speed).
  const std::string kn = presentation_of(*in.problem).wavenumber, cn = presentation_of(*in.problem).speed;
  std::ostringstream csv;
  for (const auto& n : in.varying_names) csv << n << ",";
  csv << kn << ",symmetry,rank,growth,frequency," << cn << ",error,confirmed\n";
  nlohmann::json dominant = nlohmann::json::array();
  double largest_error = 0, largest_row_error = 0, gmin = HUGE_VAL, gmax = -HUGE_VAL;
  for (const auto& c : in.cases) {
    // Modes the checks reproduce only roughly are kept and flagged, not dropped: a coarse grid
    // must not lose the dominant mode without a word (issue 10, item 3).
    const StabilityPoint point(*in.problem, grid, c.p, true);
    const std::string where = c.varying.empty() ? std::string("this point") : c.label();
    DispersionScan scan;
    try {
      scan = scan_dispersion(*in.problem, point.dispersion(), kmin, kmax, nk, nmodes);
    } catch (const SolveError&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw SolveError("dispersion at " + where + ": " + e.what() + " (dispersion.K_min, dispersion.K_max)");
    }
    for (const ScanSample& sample : scan.samples) {
      const auto& modes = sample.modes;
      for (size_t r = 0; r < modes.size(); ++r) {
        for (const auto& v : c.varying) csv << num(v.second) << ",";
        csv << num(sample.K) << "," << symmetry_code(sample.symmetry) << "," << r << "," << num(modes[r].growth()) << ","
            << num(modes[r].frequency()) << "," << num(modes[r].speed()) << "," << num(modes[r].error) << ","
            << (modes[r].confirmed ? 1 : 0) << "\n";
      }
      if (!modes.empty()) {
        largest_row_error = std::max(largest_row_error, modes[0].error);
        gmin = std::min(gmin, modes[0].growth()), gmax = std::max(gmax, modes[0].growth());
      }
    }
    const Maximum& m = scan.dominant;
    const MaximumErrors& err = scan.errors;
    // A verdict never rests on a mode the grid cannot resolve: if the dominant mode's growth is
    // not known to its sign, refuse, naming the grid.
    if (err.growth_absolute >= std::abs(m.mode.growth())) {
      if (raise) return HUGE_VAL;
      throw SolveError("dispersion at " + where + ": the dominant mode (K = " + num(m.mode.K) + ", growth " +
                       num(m.mode.growth()) + ") is not resolved on " + point.system().grid().describe() +
                       ": its growth moves by " + num(err.growth_absolute) + " against the check grid N = " +
                       std::to_string(check_resolution(grid.N)) + ", more than itself; increase discretization.N");
    }
    if (!m.mode.confirmed)
      log << "warning: at " << where << " the dominant mode is not confirmed by the checks to 1e-4 (error "
          << std::setprecision(2) << m.mode.error << " of |Omega|): increase discretization.N\n";
    nlohmann::json j;
    for (const auto& v : c.varying) j[v.first] = v.second;
    j[kn] = m.mode.K;
    j["growth"] = m.mode.growth();
    j["frequency"] = m.mode.frequency();
    j[cn] = m.mode.speed();
    j["symmetry"] = std::string(1, symmetry_code(m.mode.symmetry));
    j["N"] = grid.N;
    j["N_check"] = check_resolution(grid.N);
    j["confirmed"] = m.mode.confirmed;
    j[kn + "_error"] = err.K;
    j["growth_error"] = err.growth;
    j["growth_error_absolute"] = err.growth_absolute;
    j["frequency_error"] = err.frequency;
    j["frequency_error_absolute"] = err.frequency_absolute;
    j[cn + "_error"] = err.speed;
    j["error"] = err.largest();
    largest_error = std::max(largest_error, err.largest());
    dominant.push_back(j);
    log << (c.varying.empty() ? std::string("dominant mode") : c.label()) << ": " << kn << " = " << std::setprecision(5) << m.mode.K
        << ", growth = " << m.mode.growth() << ", " << cn << " = " << m.mode.speed() << ", class "
        << symmetry_code(m.mode.symmetry) << " (relative errors: " << kn << " " << std::setprecision(2) << err.K << ", growth "
        << err.growth << ", " << cn << " " << err.speed << ")\n";
  }
  nlohmann::json summary = dominant.size() == 1 ? dominant[0] : nlohmann::json::object();
  summary["cases"] = dominant;
  summary["error"] = largest_error;
  if (tolerance > 0) {
    if (largest_error > tolerance) return largest_error;
    summary["tolerance"] = tolerance;
  }
  out.write("dispersion.csv", csv.str());
  out.write_json("dominant.json", summary);
  if (in.plot) {
    const int lead = static_cast<int>(in.varying_names.size());
    std::ostringstream g;
    g << "set terminal pngcairo noenhanced size 1000,420 font 'Sans,10'\nset output OUT\nset datafile separator ','\n"
      << "set key outside bottom center horizontal\nset grid\nset xlabel '" << kn << "'\n"
      << "set multiplot layout 1,2 title 'least stable mode of each class (S: symmetric, A: antisymmetric density waves)'\n";
    const char* dash[] = {"1", "3", "2", "4"};
    for (int panel = 0; panel < 2; ++panel) {
      // Speeds of strongly damped modes diverge like 1/K as K -> 0; keep the scale of the dominant mode.
      double top = 0;
      for (const auto& j : dominant) top = std::max(top, std::abs(j[cn].get<double>()));
      if (panel) g << "set yrange [" << -top << ":" << 2.5 * top << "]\n";
      // With error bars the growth keeps the points' scale (a bar of an unconfirmed mode can be
      // longer than the whole curve); bars beyond it are clipped.
      const bool bars = !panel && largest_row_error > 1e-3 && gmax > gmin;
      if (bars) g << "set yrange [" << gmin - 0.1 * (gmax - gmin) << ":" << gmax + 0.1 * (gmax - gmin) << "]\n";
      g << "set ylabel '" << (panel ? cn + " -Im(Omega)/" + kn : std::string("growth Re(Omega)")) << "'\n"
        << (panel ? "" : "set arrow from graph 0, first 0 to graph 1, first 0 nohead dt 2\n") << "plot ";
      int n = 0;
      for (size_t ci = 0; ci < in.cases.size(); ++ci)
        for (Symmetry sc : symmetry_classes(*in.problem)) {
          const std::string s(1, symmetry_code(sc));
          std::string cond = "strcol(" + std::to_string(lead + 2) + ") eq '" + s + "' && $" + std::to_string(lead + 3) + " == 0";
          for (int v = 0; v < lead; ++v)
            cond += " && abs($" + std::to_string(v + 1) + " - (" + num(in.cases[ci].varying[v].second) + ")) < 1e-12";
          g << (n++ ? ", " : "") << "'dispersion.csv' every ::1 using " << lead + 1 << ":((" << cond << ") ? $"
            << lead + (panel ? 6 : 4) << " : NaN) with points pt 7 ps 0.4 lc rgb '" << (s[0] == 'S' ? "black" : "red")
            << "' dt " << dash[ci % 4] << " title '" << s << (in.cases[ci].varying.empty() ? "" : " " + in.cases[ci].label())
            << "'";
        }
      // Error bars on the growth of each class's least stable mode where they can show (an
      // error above 1e-3 of |Omega|): error |Omega| absolute.
      if (bars)
        g << ", 'dispersion.csv' every ::1 using " << lead + 1 << ":(($" << lead + 3 << " == 0) ? $" << lead + 4
          << " : NaN):($" << lead + 7 << " * sqrt($" << lead + 4 << "**2 + $" << lead + 5
          << "**2)) with yerrorbars pt 0 lc rgb 'gray40' title 'error estimate'";
      g << "\nunset arrow\n";
    }
    g << "unset multiplot\n";
    out.plot("dispersion.png", g.str());
  }
  return largest_error;
}

// discretization.tolerance: the scene's N, raised by factors of 1.5 to 300 until the dominant
// modes' estimates meet it (issue 10, item 2).
int run_dispersion(const SceneInput& in, const OutputDir& out, std::ostream& log) {
  const double tolerance = read_tolerance(in);
  GridSpec spec = in.grid;
  // fd takes N to 2000 through the sparse path (grid.hpp), Chebyshev's dense spectra to 300.
  const int cap = in.grid.method == Method::FiniteDifference ? 2000 : 300;
  const std::vector<int> ladder = tolerance_ladder(in.grid.N, std::max(in.grid.N, cap), tolerance);
  for (int N : ladder) {
    spec.N = N;
    const bool last = tolerance == 0 || N == ladder.back();
    const double e = dispersion_on(in, spec.make(), tolerance, !last, out, log);
    if (tolerance == 0 || e <= tolerance) return 0;
    if (last) throw SolveError(tolerance_not_met(in, "", e, N, "the largest over the dominant modes"));
    log << "discretization.tolerance = " << tolerance << ": N = " << N << " reaches " << std::setprecision(2) << e
        << ", raising N\n";
  }
  return 0;
}

}  // namespace

SceneKind dispersion_scene() {
  return {"dispersion",
          "growth and speed of the least stable modes against K, dominant mode refined (dispersion.csv, dominant.json, "
          "dispersion.png); figures 7, 9, 11",
          dispersion_keys, check_dispersion, run_dispersion};
}

}  // namespace nc
