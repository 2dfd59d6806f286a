#include "neutral/neutral/convergence_table.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "neutral/core/parallel_cases.hpp"
#include "neutral/neutral/neutral_system.hpp"

namespace nc {

std::vector<ConvergenceRow> convergence_table(const PdeProblem& problem, const std::vector<double>& p, int mu, double K,
                                              const std::vector<int>& cheb, const std::vector<int>& fd,
                                              const std::vector<int>& orders,
                                              const std::function<void(const std::string&)>& progress) {
  if (cheb.empty()) throw std::invalid_argument("convergence_table: no Chebyshev resolution to fix the branch on");
  const Grid finest = make_chebyshev_grid(cheb.back());
  const StabilityPoint ref_point(problem, finest, p);
  const Mode ref_mode = least_stable(ref_point.dispersion(), K);
  std::vector<Resolution> tasks;
  std::vector<double> cost;  // dense solves: N^3
  for (int n : cheb) tasks.push_back({"chebyshev", n, 0});
  for (int o : orders)
    for (int n : fd) tasks.push_back({"fd" + std::to_string(o), n, o});
  for (const auto& t : tasks) cost.push_back(std::pow(static_cast<double>(t.N), 3));
  CaseOptions co;
  co.cost = cost;
  co.threads = 1;
  co.in_order = true;
  co.done = [&progress](size_t, const std::string& bytes) {
    if (progress) progress(nlohmann::json::from_cbor(bytes)["log"].get<std::string>());
  };
  auto run = [&](size_t i) {
    const Resolution& t = tasks[i];
    const Grid g = t.order ? make_fd_grid(t.N, t.order) : make_chebyshev_grid(t.N);
    const auto t0 = std::chrono::steady_clock::now();
    const NeutralPoint np = solve_critical_point_near(problem, g, p, mu, K, ref_mode.symmetry, ref_mode.omega);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!np.converged) throw SolveError("convergence: " + t.method + " N = " + std::to_string(g.N) + ": " + np.message);
    std::ostringstream line;
    line << "  " << std::setw(10) << t.method << " N = " << std::setw(4) << g.N << ": " << std::setprecision(12) << np.mu
         << "  (" << std::setprecision(3) << s << " s)" << std::endl;
    const std::vector<std::uint8_t> b =
        nlohmann::json::to_cbor(nlohmann::json{{"row", {s, np.K, np.mu, np.omega}}, {"log", line.str()}});
    return std::string(b.begin(), b.end());
  };
  const std::vector<std::string> results = run_cases(tasks.size(), run, co);
  std::vector<ConvergenceRow> rows;
  for (size_t i = 0; i < tasks.size(); ++i) {
    const nlohmann::json r = nlohmann::json::from_cbor(results[i])["row"];
    rows.push_back({tasks[i].method, tasks[i].N, r[0].get<double>(), r[1].get<double>(), r[2].get<double>(), r[3].get<double>()});
  }
  return rows;
}

}  // namespace nc
