// Scene convergence: the critical point of one branch at increasing N for each discretisation
// offered (Chebyshev; finite differences of each order asked for), with the wall time of each
// solve: error against run time, the measure of a method's worth.
#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "kinds.hpp"
#include "neutral/neutral/convergence_table.hpp"

namespace nc {
namespace {

std::vector<KeySpec> convergence_keys(const PdeProblem& problem) {
  const KeySpec mu = parameter_key(problem, "convergence.solve_for", "", "the parameter solved for (its scene value is the guess)");
  const KeySpec k = positive_key("convergence.K", "", "guess of the wavenumber");
  KeySpec cheb{"convergence.chebyshev_N", KeyType::Integer};
  cheb.list_only = true;
  cheb.min = 8;
  cheb.max = 400;
  cheb.help = "Chebyshev resolutions, ascending (to 400: each is a dense bordered Newton with its estimate on the check "
              "grid 1.5 N, complex LUs of about 1200 unknowns at N = 400, seconds each)";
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
  const int imu = in.problem->param_index(f.string("convergence.solve_for"));
  const double K = f.number("convergence.K");
  // Resolutions as integers (the schema's Integer type has checked them).
  auto ints = [&](const std::string& key) {
    std::vector<int> v;
    for (double x : f.numbers(key)) v.push_back(static_cast<int>(x));
    return v;
  };
  const std::vector<int> cheb = ints("convergence.chebyshev_N");
  if (cheb.empty()) f.fail("convergence.chebyshev_N", "'convergence.chebyshev_N' needs at least one resolution");
  const std::vector<ConvergenceRow> rows =
      convergence_table(*in.problem, in.cases[0].p, imu, K, cheb, ints("convergence.fd_N"), ints("convergence.fd_orders"),
                        [&log](const std::string& line) { log << line << std::flush; });
  double reference = 0;
  for (const auto& r : rows)
    if (r.method == "chebyshev") reference = r.mu;  // the finest Chebyshev value
  reference = f.number("convergence.reference", reference);
  std::ostringstream csv;
  csv << "method,N,seconds," << presentation_of(*in.problem).wavenumber << ",mu,frequency,error\n";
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
