// Scene convergence: the critical point of one branch at increasing N for each discretisation
// offered (Chebyshev; finite differences of each order asked for), with the wall time of each
// solve: error against run time, the measure of a method's worth.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "kinds.hpp"
#include "neutral/core/parallel_cases.hpp"
#include "neutral/neutral/neutral_system.hpp"

namespace nc {
namespace {

std::vector<KeySpec> convergence_keys(const PdeProblem& problem) {
  const KeySpec mu = parameter_key(problem, "convergence.solve_for", "", "the parameter solved for (its scene value is the guess)");
  const KeySpec k = positive_key("convergence.K", "", "guess of the wavenumber");
  KeySpec cheb{"convergence.chebyshev_N", KeyType::Integer};
  cheb.list_only = true;
  cheb.min = 8;
  cheb.max = 400;
  cheb.help = "Chebyshev resolutions, ascending";
  KeySpec fd{"convergence.fd_N", KeyType::Integer};
  fd.list_only = true;
  fd.min = 8;
  fd.max = kSparseFrom;  // the critical point's bordered Newton is dense (discretization.N)
  fd.default_text = "[]";
  fd.help = "finite-difference resolutions, ascending (to " + std::to_string(kSparseFrom) +
            ": the bordered Newton factors the dense class pencil)";
  KeySpec orders{"convergence.fd_orders", KeyType::Integer};
  orders.list_only = true;
  orders.min = 2;
  orders.max = 8;
  orders.default_text = "[2, 4, 6]";
  orders.help = "finite-difference orders";
  KeySpec ref{"convergence.reference", KeyType::Number};
  ref.default_text = "(the finest Chebyshev value)";
  ref.help = "published value of the solved parameter to measure errors against";
  return {mu, k, cheb, fd, orders, ref};
}

void check_convergence(const SceneInput& in) {
  check_parameter_key(in, "convergence.solve_for");
  if (in.cases.size() != 1) in.file.fail("", "a convergence scene takes single parameter values");
}

int run_convergence(const SceneInput& in, const OutputDir& out, std::ostream& log) {
  const auto& f = in.file;
  const int imu = in.problem->param_index(f.string("convergence.solve_for", ""));
  const double K = f.number("convergence.K", 1.0);
  const auto cheb = f.numbers("convergence.chebyshev_N", {});
  const auto fd = f.numbers("convergence.fd_N", {});
  const auto orders = f.numbers("convergence.fd_orders", {2, 4, 6});
  struct Row { std::string method; int N; double seconds, K, mu, omega; };
  std::vector<Row> rows;
  // The branch is fixed on the finest Chebyshev grid (resolution-checked); every other grid
  // starts from its raw eigenvalue nearest that mode, so coarse grids show their real error.
  if (cheb.empty()) f.fail("convergence.chebyshev_N", "'convergence.chebyshev_N' needs at least one resolution");
  const Grid finest = make_chebyshev_grid(static_cast<int>(cheb.back()));
  const StabilityPoint ref_point(*in.problem, finest, in.cases[0].p);
  const Mode ref_mode = least_stable(ref_point.dispersion(), K);
  // Every resolution a case (parallel_cases.hpp), one at a time in each process so that its
  // seconds are those of a solve alone; under mpirun the ranks share them out.
  struct Task { std::string method; int N, order; };
  std::vector<Task> tasks;
  std::vector<double> cost;  // dense solves: N^3
  for (double n : cheb) tasks.push_back({"chebyshev", static_cast<int>(n), 0});
  for (double o : orders)
    for (double n : fd) tasks.push_back({"fd" + std::to_string(static_cast<int>(o)), static_cast<int>(n), static_cast<int>(o)});
  for (const auto& t : tasks) cost.push_back(std::pow(static_cast<double>(t.N), 3));
  CaseOptions co;
  co.cost = cost;
  co.threads = 1;
  co.in_order = true;
  co.done = [&log](size_t, const std::string& bytes) { log << nlohmann::json::from_cbor(bytes)["log"].get<std::string>() << std::flush; };
  auto run = [&](size_t i) {
    const Task& t = tasks[i];
    const Grid g = t.order ? make_fd_grid(t.N, t.order) : make_chebyshev_grid(t.N);
    const auto t0 = std::chrono::steady_clock::now();
    const NeutralPoint np =
        solve_critical_point_near(*in.problem, g, in.cases[0].p, imu, K, ref_mode.symmetry, ref_mode.omega);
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
  for (size_t i = 0; i < tasks.size(); ++i) {
    const nlohmann::json r = nlohmann::json::from_cbor(results[i])["row"];
    rows.push_back({tasks[i].method, tasks[i].N, r[0].get<double>(), r[1].get<double>(), r[2].get<double>(), r[3].get<double>()});
  }
  double reference = 0;
  for (const auto& r : rows)
    if (r.method == "chebyshev") reference = r.mu;  // the finest Chebyshev value
  reference = f.number("convergence.reference", reference);
  std::ostringstream csv;
  csv << "method,N,seconds,K,mu,frequency,error\n";
  for (const auto& r : rows)
    csv << r.method << "," << r.N << "," << num(r.seconds) << "," << num(r.K) << "," << num(r.mu) << "," << num(r.omega)
        << "," << num(std::abs(r.mu - reference) / std::abs(reference)) << "\n";
  out.write("convergence.csv", csv.str());
  nlohmann::json j;
  j["reference"] = reference;
  j["solve_for"] = in.problem->parameters()[imu].name;
  out.write_json("summary.json", j);
  if (in.plot) {
    std::ostringstream g;
    g << "set terminal pngcairo noenhanced size 720,520 font 'Sans,10'\nset output OUT\nset datafile separator ','\n"
      << "set logscale xy\nset grid\nset key top right\nset xlabel 'wall time of the critical point (s)'\n"
      << "set ylabel 'relative error of " << in.problem->parameters()[imu].name << "'\n"
      << "set title '" << in.problem->name() << ": error against run time'\nplot ";
    std::vector<std::string> methods;
    for (const auto& r : rows)
      if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
    for (size_t m = 0; m < methods.size(); ++m)
      g << (m ? ", " : "") << "'convergence.csv' every ::1 using ((strcol(1) eq '" << methods[m]
        << "' && $7 > 0) ? $3 : NaN):7 with linespoints pt 7 lw 2 title '" << methods[m] << "'";
    g << "\n";
    out.plot("convergence.png", g.str());
  }
  return 0;
}

}  // namespace

SceneKind convergence_scene() {
  return {"convergence", "critical point at increasing N per discretisation, with wall times (convergence.csv, convergence.png)",
          convergence_keys, check_convergence, run_convergence, nullptr, nullptr, true};
}

}  // namespace nc
