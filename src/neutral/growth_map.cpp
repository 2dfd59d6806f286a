#include "neutral/neutral/growth_map.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "neutral/base/base_state.hpp"
#include "neutral/neutral/brute_force.hpp"

namespace nc {

namespace {
// A point's coordinate in an error message, as result files print it.
std::string shown(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
}  // namespace

std::vector<double> map_point(std::vector<double> p, const MapAxis& x, const MapAxis& y, const MapCell& c, double& K) {
  for (const auto& [ax, v] : {std::pair<const MapAxis*, double>{&x, c.x}, {&y, c.y}})
    if (ax->param < 0)
      K = v;
    else
      p[ax->param] = v;
  return p;
}

std::vector<MapCell> growth_map(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p,
                                const MapAxis& x, const MapAxis& y, const std::vector<double>& Ks,
                                const CaseOptions& options) {
  const bool at_K = x.param < 0 || y.param < 0;
  std::vector<MapCell> cells;
  for (int j = 0; j < y.n; ++j)
    for (int i = 0; i < x.n; ++i) {
      MapCell c;
      c.x = x.parameter(x.value(i));
      c.y = y.parameter(y.value(j));
      cells.push_back(c);
    }
  // Every point a case, its result as CBOR (doubles bit for bit across ranks).
  const std::vector<std::string> results = run_cases(
      cells.size(),
      [&](size_t k) {
        double K = 0;
        const std::vector<double> q = map_point(p, x, y, cells[k], K);
        Mode m;
        try {
          m = at_K ? least_stable(StabilityPoint(problem, grid, q).dispersion(), K) : dominant_growth(problem, grid, q, Ks).mode;
        } catch (const std::exception& e) {
          throw SolveError("contour map at " + x.column + " = " + shown(cells[k].x) + ", " + y.column + " = " + shown(cells[k].y) +
                           ": " + e.what());
        }
        const nlohmann::json j{m.growth(), m.K, std::string(1, symmetry_code(m.symmetry)), m.error, m.error * std::abs(m.omega)};
        const std::vector<std::uint8_t> b = nlohmann::json::to_cbor(j);
        return std::string(b.begin(), b.end());
      },
      options);
  for (size_t k = 0; k < cells.size(); ++k) {
    const nlohmann::json j = nlohmann::json::from_cbor(results[k]);
    cells[k].growth = j[0].get<double>();
    cells[k].K = j[1].get<double>();
    cells[k].symmetry = j[2].get<std::string>()[0];
    cells[k].error_estimate = j[3].get<double>();
    cells[k].growth_error = j[4].get<double>();
  }
  return cells;
}

}  // namespace nc
