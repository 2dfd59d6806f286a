#include "neutral/stability/pencil_cache.hpp"

#include <algorithm>
#include <cmath>

#include "neutral/core/work_counters.hpp"

namespace nc {

PencilCache::PencilCache(const PdeProblem& problem, const Grid& grid, size_t capacity)
    : problem_(problem), system_(problem, grid), capacity_(std::max<size_t>(capacity, 1)) {}

std::vector<double> PencilCache::key(const std::vector<double>& p) const {
  std::vector<double> k = p;
  for (const auto& c : system_.constraints()) k[c.unknown_param] = 0;
  return k;
}

void check_admissible(const PdeProblem& problem, const std::vector<double>& p) {
  const auto info = problem.parameters();
  for (size_t k = 0; k < info.size(); ++k) {
    if (info[k].user_set() && !info[k].range.contains(p[k]))
      throw SolveError(info[k].name + " = " + std::to_string(p[k]) + " is outside its range");
  }
  const auto joint = problem.check_parameters(p.data());
  if (!joint.first.empty()) throw SolveError("outside the parameters' joint range: " + joint.second);
}

PencilCache::Entry& PencilCache::at(const std::vector<double>& p) {
  const std::vector<double> kp = key(p);
  auto it = entries_.find(kp);
  if (it != entries_.end()) return it->second;
  check_admissible(problem_, p);
  // From the nearest cached state only: a warm start that fails means the trial point is far,
  // and the caller cuts its step; a cold homotopy there would cost more than the whole step.
  warm_from_nearest(p);
  return store(kp, warm_derivatives_ ? warm_solve(p) : solve_base_state(system_, p));
}

// The last state solved is usually the nearest, but not after a Newton iterate of a caller
// that wandered (seen: a long-wave Newton's width 3e-14 at e_w = 1, N = 40): every later
// state then started from it and failed. The nearest by the largest relative change of a
// given parameter (entries are few, 12 at most).
void PencilCache::warm_from_nearest(const std::vector<double>& p) {
  auto distance = [&](const std::vector<double>& q) {
    double d = 0;
    for (int k : system_.given_parameters()) d = std::max(d, std::abs(p[k] - q[k]) / std::max(std::abs(q[k]), 1e-3));
    return d;
  };
  if (!warm_derivatives_) return;
  double best = distance(warm_.p);
  for (const auto& [kp, e] : entries_) {
    const double d = distance(e.state.p);
    if (d < best) best = d, warm_ = e.state, warm_derivatives_ = e.derivatives;
  }
}

void PencilCache::insert(const BaseState& state) {
  const std::vector<double> kp = key(state.p);
  if (entries_.find(kp) == entries_.end()) store(kp, state);
}

PencilCache::Entry& PencilCache::store(const std::vector<double>& kp, BaseState st) {
  if (order_.size() >= capacity_) {
    entries_.erase(order_.front());
    order_.erase(order_.begin());
  }
  order_.push_back(kp);
  Entry& e = entries_[kp];
  e.nodes = linearize_nodes(system_, st, 0, class_first_node(problem_, system_.grid().N));  // only ever built into a class
  e.state = std::move(st);
  e.derivatives = factor(e.state);
  warm_ = e.state;
  warm_derivatives_ = e.derivatives;
  return e;
}

// The LU is left to factored(), on first use: a state no tangent or warm start needs (a single
// critical point's last iterate) needs no Jacobian.
std::shared_ptr<PencilCache::Derivatives> PencilCache::factor(const BaseState&) {
  auto d = std::make_shared<Derivatives>();
  d->dfdp.setZero(system_.size(), problem_.n_params());
  d->have.assign(problem_.n_params(), 0);
  return d;
}

namespace {
// d with its LU of the base Jacobian at `state`, computed now if not yet (an empty LU).
PencilCache::Derivatives& factored(const BaseSystem& system, const BaseState& state, PencilCache::Derivatives& d) {
  if (d.lu.rows() == 0) {
    Eigen::MatrixXd J;
    system.jacobian(state.x, state.p, J);
    d.lu.compute(J);
  }
  return d;
}
}  // namespace

void PencilCache::fill_columns(const BaseState& state, Derivatives& d, const std::vector<int>& ks) const {
  std::vector<int> missing;
  for (int k : ks)
    if (!d.have[k]) missing.push_back(k);
  if (missing.empty()) return;
  Eigen::MatrixXd cols;
  system_.derivatives(state.x, state.p, nullptr, missing, &cols);
  for (int k : missing) {
    d.dfdp.col(k) = cols.col(k);
    d.have[k] = 1;
  }
}

// The tangent predictor x + dx/dp (p - p_warm) and chord iterations with the warm state's
// factored Jacobian: residuals only, no assembly (a step of a continuation moves the state
// little, so the chord contracts fast). If it does not settle in a few iterations, the full
// warm Newton (solve_base_state_from) decides.
BaseState PencilCache::warm_solve(const std::vector<double>& p) {
  ++work_counters().base_solves;
  Eigen::VectorXd dp = Eigen::VectorXd::Zero(static_cast<int>(p.size()));
  std::vector<int> moved;
  for (int k : system_.given_parameters())
    if (p[k] != warm_.p[k]) dp(k) = p[k] - warm_.p[k], moved.push_back(k);
  // The columns of parameters that did not move would multiply zeros: not computed.
  Derivatives& d = factored(system_, warm_, *warm_derivatives_);
  fill_columns(warm_, d, moved);
  Eigen::VectorXd x = warm_.x + d.lu.solve(-(d.dfdp * dp));
  Eigen::VectorXd f;
  const Eigen::PartialPivLU<Eigen::MatrixXd>* lu = &d.lu;
  Eigen::PartialPivLU<Eigen::MatrixXd> fresh;
  double previous = HUGE_VAL, first = HUGE_VAL;
  int refreshed = 0;
  for (int it = 0; it < 20 && x.allFinite(); ++it) {
    if (!system_.residual(x, p, f)) break;
    const double r = f.lpNorm<Eigen::Infinity>();
    // Converged: to round-off (what the base state feeds, a2 above all, differentiates it
    // four times in K: a state converged only to 1e-10 gives a2 to 1e-9), i.e. below 1e-13 or
    // where the iteration stops contracting below 1e-8 (rows of size width^2 put the floor
    // above a fixed tolerance). Chord iterations cost a residual each.
    if (r < 1e-13 || (r < 1e-8 && r > 0.5 * previous)) {
      BaseState st;
      st.x = x;
      st.p = system_.with_unknowns(x, p);
      st.residual = r;
      st.newton.converged = true;
      st.newton.iterations = it;
      st.newton.residual = r;
      return st;
    }
    if (it == 0) first = r;
    if (!(r < 1e3 * first)) break;  // diverging: the damped Newton below
    if (r > 0.5 * previous && r >= 1e-8) {
      // Contracting too slowly for the old Jacobian (a long step): one new one, at x.
      if (++refreshed > 2) break;
      Eigen::MatrixXd J;
      if (!system_.jacobian(x, p, J)) break;
      fresh.compute(J);
      lu = &fresh;
    }
    previous = r;
    x -= lu->solve(f);
  }
  return solve_base_state_from(system_, p, warm_);
}

const ClassPencil& PencilCache::class_pencil(const std::vector<double>& p, Symmetry s) {
  Entry& e = at(p);
  auto& c = e.classes[s == Symmetry::Symmetric ? 0 : 1];
  if (!c) c = std::make_unique<ClassPencil>(build_class_pencil(e.nodes, problem_, system_.grid(), s));
  return *c;
}

Eigen::VectorXd PencilCache::tangent(const std::vector<double>& p, int k) {
  Entry& e = at(p);
  Derivatives& d = factored(system_, e.state, *e.derivatives);
  fill_columns(e.state, d, {k});
  return d.lu.solve(-d.dfdp.col(k));
}

std::vector<Pencil> PencilCache::class_pencil_derivatives(const std::vector<double>& p, Symmetry s, const std::vector<int>& ks) {
  std::vector<Pencil> out;
  const int first = class_first_node(problem_, system_.grid().N);
  // At most kMaxTangents directions per pass over the nodes.
  for (size_t start = 0; start < ks.size(); start += kMaxTangents) {
    const std::vector<int> part(ks.begin() + start, ks.begin() + std::min(ks.size(), start + kMaxTangents));
    std::vector<Eigen::VectorXd> dx;
    for (int k : part) dx.push_back(tangent(p, k));
    const NodeTangents nodes = linearize_nodes_along(system_, at(p).state, dx, part, 0, first);
    for (const NodeLinearization& d : nodes.along) out.push_back(build_class_pencil(d, problem_, system_.grid(), s).pencil);
  }
  return out;
}

ClassPencil PencilCache::moved_class_pencil(const std::vector<double>& p, Symmetry s, int k, double h) {
  const Eigen::VectorXd t = tangent(p, k);
  const BaseState& st = at(p).state;
  BaseState moved = st;
  moved.x = st.x + h * t;
  moved.p[k] += h;
  moved.p = system_.with_unknowns(moved.x, moved.p);
  return build_class_pencil(linearize_nodes(system_, moved, 0, class_first_node(problem_, system_.grid().N)), problem_, system_.grid(), s);
}

}  // namespace nc
