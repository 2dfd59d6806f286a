#include "neutral/stability/pencil_cache.hpp"

namespace nc {

PencilCache::PencilCache(const PdeProblem& problem, const Grid& grid) : problem_(problem), system_(problem, grid) {}

std::vector<double> PencilCache::key(const std::vector<double>& p) const {
  std::vector<double> k = p;
  for (const auto& c : system_.constraints()) k[c.unknown_param] = 0;
  return k;
}

PencilCache::Entry& PencilCache::at(const std::vector<double>& p) {
  const std::vector<double> kp = key(p);
  auto it = entries_.find(kp);
  if (it != entries_.end()) return it->second;
  const auto info = problem_.parameters();
  for (size_t k = 0; k < info.size(); ++k) {
    if (info[k].yaml_path.empty()) continue;
    const bool low = info[k].min_inclusive ? p[k] < info[k].min : p[k] <= info[k].min;
    const bool high = info[k].max_inclusive ? p[k] > info[k].max : p[k] >= info[k].max;
    if (low || high) throw SolveError(info[k].name + " = " + std::to_string(p[k]) + " is outside its range");
  }
  const auto joint = problem_.check_parameters(p.data());
  if (!joint.first.empty()) throw SolveError("outside the parameters' joint range: " + joint.second);
  // From the last solved state only: a warm start that fails means the trial point is far,
  // and the caller cuts its step; a cold homotopy there would cost more than the whole step.
  BaseState st = have_warm_ ? solve_base_state_from(system_, p, warm_) : solve_base_state(system_, p);
  warm_ = st;
  have_warm_ = true;
  if (order_.size() >= 12) {
    entries_.erase(order_.front());
    order_.erase(order_.begin());
  }
  order_.push_back(kp);
  Entry& e = entries_[kp];
  e.full = linearize(system_, st);
  e.state = std::move(st);
  return e;
}

const ClassPencil& PencilCache::class_pencil(const std::vector<double>& p, Symmetry s) {
  Entry& e = at(p);
  auto& c = e.classes[s == Symmetry::Symmetric ? 0 : 1];
  if (!c) c = std::make_unique<ClassPencil>(restrict_to_class(e.full, problem_, system_.grid().N, s));
  return *c;
}

Eigen::VectorXd PencilCache::tangent(const std::vector<double>& p, int k) {
  Entry& e = at(p);
  if (!e.base_lu) {
    Eigen::MatrixXd J;
    system_.jacobian(e.state.x, e.state.p, J, &e.dfdp);
    e.base_lu = std::make_unique<Eigen::PartialPivLU<Eigen::MatrixXd>>(J);
  }
  return e.base_lu->solve(-e.dfdp.col(k));
}

ClassPencil PencilCache::moved_class_pencil(const std::vector<double>& p, Symmetry s, int k, double h) {
  const Eigen::VectorXd t = tangent(p, k);
  const BaseState& st = at(p).state;
  BaseState moved = st;
  moved.x = st.x + h * t;
  moved.p[k] += h;
  moved.p = system_.with_unknowns(moved.x, moved.p);
  return restrict_to_class(linearize(system_, moved), problem_, system_.grid().N, s);
}

}  // namespace nc
