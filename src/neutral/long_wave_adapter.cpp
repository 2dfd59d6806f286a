#include "traced_adapters.hpp"

namespace nc::tracing {

LongWaveAdapter::LongWaveAdapter(PencilCache& cache, std::vector<double> p, int along, int mu, LongWaveState& state, bool secant)
    : TracedAdapter(cache.problem(), along),
      secant_(secant && std::isfinite(state.a2_lnmu) && state.a2_lnmu != 0),
      cache_(cache), p_(std::move(p)), mu_(mu), state_(state), anchor_(state) {
  if (secant_) {
    scale_ = std::abs(state.a2_lnmu);
    return;
  }
  Eigen::VectorXd d;
  if (parameter_derivative(reduced(Eigen::Vector3d(0, 0, p_[mu_])), p_, mu_, d) && d(0) != 0)
    scale_ = std::abs(d(0) * p_[mu_]) * scale_;
}

LongWaveAdapter::Memo& LongWaveAdapter::expansion_at(const std::vector<double>& q) const {
  const BaseState& st = cache_.at(q).state;
  Memo& m = memo_;
  if (m.valid && m.q == q && m.x.size() == st.x.size() && m.x == st.x) {
    if (m.series) state_ = m.state;
    return m;
  }
  m.valid = false;
  m.da2.clear();
  LongWaveState s = state_;
  std::shared_ptr<const LongWaveSeries> series;
  const bool ok = s.series_from(anchor_, cache_.class_pencil(q, Symmetry::Symmetric).pencil, series);
  if (ok) s.where = q;
  m.series = ok ? series : nullptr;
  m.state = s;
  m.q = q;
  m.x = st.x;
  m.valid = true;
  if (ok) state_ = s;
  return m;
}

bool LongWaveAdapter::residual(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::VectorXd& f) const {
  if (!trusted(x, p)) return false;
  try {
    f.resize(1);
    const Memo& m = expansion_at(at(p, full(x)(2)));
    if (!m.series) {
      last_refusal_ = "the long-wave branch is not clearly the one of the solve's start there";
      return false;
    }
    f(0) = m.series->expansion().a2 / scale_;
    if (!std::isfinite(f(0))) return false;
    if (x(0) != last_.x) before_ = last_, last_ = {x(0), f(0)};
    return true;
  } catch (const std::exception& ex) {
    last_refusal_ = ex.what();
    return false;
  }
}

bool LongWaveAdapter::jacobian(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::MatrixXd& J) const {
  if (secant_) {
    if (!trusted(x, p)) return false;
    // At the first iterate the last solved point's slope (F is scaled by it: +-1), then the
    // secant through the last two residuals.
    double slope = state_.a2_lnmu / scale_;
    // A secant through two residuals that differ by little more than a2's round-off (F about
    // 1e-10 here) is noise: figure 6's rows took it as the next row's first slope and started
    // one digit better instead of three. Such a pair keeps the slope it has.
    if (x(0) == last_.x && std::isfinite(before_.x) && before_.x != last_.x && std::abs(last_.f - before_.f) > kSecantFloor) {
      const double s = (last_.f - before_.f) / (last_.x - before_.x);
      if (std::isfinite(s) && s != 0) slope = s;
    }
    state_.a2_lnmu = slope * scale_;
    J = Eigen::MatrixXd::Constant(1, 1, slope);
    return true;
  }
  Eigen::VectorXd d;
  if (!parameter_derivative(x, p, mu_, d)) return false;
  J = d * full(x)(2);  // dF/d(ln mu)
  state_.a2_lnmu = J(0, 0) * scale_;
  return true;
}

bool LongWaveAdapter::parameter_derivative(const Eigen::VectorXd& x, const std::vector<double>& p, int k,
                                           Eigen::VectorXd& d) const {
  std::vector<double> v;
  if (!parameter_derivatives(x, p, {k}, v)) return false;
  d = Eigen::VectorXd::Constant(1, v[0]);
  return true;
}

bool LongWaveAdapter::parameter_derivatives(const Eigen::VectorXd& x, const std::vector<double>& p, const std::vector<int>& ks,
                                            std::vector<double>& d) const {
  if (!trusted(x, p)) return false;
  try {
    const std::vector<double> q = at(p, full(x)(2));
    Memo& m = expansion_at(q);
    if (!m.series) return false;
    std::vector<int> missing;
    for (int k : ks)
      if (!m.da2.count(k)) missing.push_back(k);
    if (!missing.empty()) {
      const std::vector<Pencil> dP = cache_.class_pencil_derivatives(q, Symmetry::Symmetric, missing);
      for (size_t j = 0; j < missing.size(); ++j) m.da2[missing[j]] = m.series->derivative(dP[j], 2).at(2).real();
    }
    d.clear();
    for (int k : ks) d.push_back(m.da2.at(k) / scale_);
    if (m.da2.count(mu_)) state_.a2_lnmu = m.da2.at(mu_) * q[mu_];
    for (double v : d)
      if (!std::isfinite(v)) return false;
    return true;
  } catch (const std::exception& ex) {
    last_refusal_ = ex.what();
    return false;
  }
}

}  // namespace nc::tracing
