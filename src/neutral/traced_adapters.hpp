// The systems the tracer hands to LOCA: a finite-K branch's bordered neutral system and the
// long-wave branch's a2 = 0, with the trust region every traced system shares.
#pragma once

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "neutral/continuation/arclength.hpp"
#include "neutral/neutral/neutral_system.hpp"
#include "neutral/stability/long_wave.hpp"
#include "neutral/stability/pencil_cache.hpp"

namespace nc::tracing {

// What LOCA traces, with the guards every traced system shares. LOCA scales the arclength so
// that the parameter's share stays near one half, so a step can move `along` much further
// than max_step, and a corrector iterate can wander onto another solution (seen: from nubar
// 0.1 to 0.002). Iterates beyond `radius` in `along`, or changing mu by half, from the last
// accepted point are refused: LOCA then cuts the step. Once halted every evaluation is
// refused: LOCA cuts its step to the minimum and gives up at once (refusals cost nothing),
// which ends a run at an accepted point without a status test of our own (one changes how the
// Stepper lands on its bound).
class TracedAdapter : public ParametrizedSystem {
 public:
  TracedAdapter(const PdeProblem& problem, int along) : problem_(problem), along_(along) {}
  std::vector<std::string> parameter_names() const override {
    std::vector<std::string> n;
    for (const auto& i : problem_.parameters()) n.push_back(i.name);
    return n;
  }
  virtual Eigen::Vector3d full(const Eigen::VectorXd& x) const = 0;  // (omega, K, mu)
  virtual Eigen::VectorXd reduced(const Eigen::Vector3d& z) const = 0;
  void set_trust(double along, double mu, double radius) { trust_along_ = along, trust_mu_ = mu, trust_radius_ = radius; }
  void halt() { halted_ = true; }
  // Why the last refused evaluation was refused (a parameter out of range, a failed base state).
  const std::string& last_refusal() const { return last_refusal_; }

 protected:
  bool trusted(const Eigen::VectorXd& x, const std::vector<double>& p) const {
    if (halted_) return false;
    if (!std::isfinite(trust_radius_)) return true;  // no trust region set (a plain Newton solve)
    const Eigen::Vector3d z = full(x);
    // K -> -K maps a neutral point onto its mirror image (Omega(-K) = conj Omega(K)): a
    // corrector that crosses K = 0 has left the branch (a finite-K branch reaching K = 0 is a
    // switch to the long-wave branch, found between accepted rows).
    return std::abs(p[along_] - trust_along_) <= trust_radius_ && std::abs(z(2) - trust_mu_) <= 0.5 * std::abs(trust_mu_) && z(1) >= 0;
  }
  const PdeProblem& problem_;
  int along_;
  mutable std::string last_refusal_;

 private:
  double trust_along_ = 0, trust_mu_ = 0, trust_radius_ = HUGE_VAL;
  bool halted_ = false;
};

// The bordered neutral system of a finite-K branch: x = (omega, K, mu), parameter `along`.
class NeutralAdapter : public TracedAdapter {
 public:
  NeutralAdapter(NeutralSystem& ns, int along) : TracedAdapter(ns.system().problem(), along), ns_(ns) {}
  int size() const override { return 3; }
  Eigen::Vector3d full(const Eigen::VectorXd& x) const override { return x.head<3>(); }
  Eigen::VectorXd reduced(const Eigen::Vector3d& z) const override { return z; }
  bool residual(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::VectorXd& f) const override {
    if (!trusted(x, p)) return false;
    try {
      ns_.set_parameter(along_, p[along_]);
      f = ns_.evaluate(full(x)).F;
      return f.allFinite();
    } catch (const std::exception& ex) {
      last_refusal_ = ex.what();
      return false;
    }
  }
  bool jacobian(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::MatrixXd& J) const override {
    if (!trusted(x, p)) return false;
    try {
      ns_.set_parameter(along_, p[along_]);
      const Eigen::Vector3d z = full(x);
      J = ns_.jacobian(z, ns_.evaluate(z));
      return J.allFinite();
    } catch (const std::exception& ex) {
      last_refusal_ = ex.what();
      return false;
    }
  }
  bool parameter_derivative(const Eigen::VectorXd& x, const std::vector<double>& p, int k, Eigen::VectorXd& d) const override {
    if (!trusted(x, p)) return false;
    try {
      ns_.set_parameter(along_, p[along_]);
      const Eigen::Vector3d z = full(x);
      d = ns_.parameter_column(z, ns_.evaluate(z), k);
      return d.allFinite();
    } catch (const std::exception& ex) {
      last_refusal_ = ex.what();
      return false;
    }
  }

 private:
  NeutralSystem& ns_;
};

// The mass mode's long-wave expansion along a curve: the last q0 chooses the branch when L0
// has more than one null vector (long_wave.hpp), and the last null dimension saves an LU.
struct LongWaveState {
  Eigen::VectorXcd q0;
  int null_dimension = 0;
  double c1 = 0, a4 = 0;
  // Re w1 of the last expansion: round-off (below 1e-9 on figure 6 at N = 48, 64, and at e_w
  // 0.97, 1, e_p 0.9) unless two of L0's null branches have coalesced into a complex pair, where
  // the mode grows at first order in K and a2 = 0 is no neutral point (figure 6 at N = 32 near
  // nubar 0.3104: 9e-3, the mass mode and the grid sawtooth of wall-row variant 0).
  double re_w1 = 0;
  // da2/d(ln mu) at the last point solved (exact, or the last secant): the next solve's first
  // Newton slope, so that a row costs expansions only (LongWaveAdapter, secant mode).
  double a2_lnmu = NAN;
  // The step in `along` the traced branch took last (NaN: none yet): the next stretch starts
  // with it instead of half the step bound (Tracer::trace_long_wave_to).
  double step = NAN;
  // The parameters of the pencil c1 and a4 are from, where the caller knows them (empty: not
  // known): a row's a4 test reads the a4 its Newton left instead of expanding again.
  std::vector<double> where;
  LongWaveExpansion expand(const Pencil& P) { return series(P)->expansion(); }
  // The same, kept with its LU for derivatives.
  std::shared_ptr<const LongWaveSeries> series(const Pencil& P) {
    where.clear();
    auto s = std::make_shared<const LongWaveSeries>(P, 4, q0.size() ? &q0 : nullptr, null_dimension);
    const LongWaveExpansion& e = s->expansion();
    q0 = e.q[0];
    null_dimension = e.null_dimension;
    c1 = e.c1;
    a4 = e.a4;
    re_w1 = e.w[1].real();
    return s;
  }
  // The expansion at P on the branch of `from` (its q0), into *this; false where that branch is
  // not clearly one of L0's null vectors there. The granular pencils have two (the mass mode's
  // and another, with w1 near it); the largest overlap with q0 between consecutive accepted
  // long-wave points was 0.964-0.9996 (e_w = 1, N = 40, after the A -> long-wave switch),
  // while a line-search iterate 40% away in width had 0.856 with the other branch, whose a2
  // root the Newton then converged to (kinematic speed 3.87 for 8.2, a false boundary).
  bool expand_from(const LongWaveState& from, const Pencil& P, LongWaveExpansion& e) {
    std::shared_ptr<const LongWaveSeries> s;
    if (!series_from(from, P, s)) return false;
    e = s->expansion();
    return true;
  }
  bool series_from(const LongWaveState& from, const Pencil& P, std::shared_ptr<const LongWaveSeries>& out) {
    LongWaveState s = from;
    out = s.series(P);
    const LongWaveExpansion& e = out->expansion();
    if (e.null_dimension > 1 && from.q0.size() && e.overlap < 0.9) return false;
    *this = s;
    return true;
  }
};

// The long-wave neutral condition a2(along, mu) = 0 exactly (the K^2 coefficient of the mass
// mode's growth, by its regular expansion in K): x = (ln mu), solved by Newton at fixed `along`
// (trace_long_wave_to); ln mu makes the steep stretch near a switch (65 -> 39 over 0.005 in
// nubar) as long as the rest. da2/dp exact: the class pencil's derivative along the base
// tangent (second-order AD) through the expansion's LU (LongWaveSeries::derivative).
// F = a2 / scale with scale = |da2/dmu| mu at the branch's start:
// F is then the relative error of mu, and a tolerance on it one on the width (a2 itself has a
// round-off floor near 1e-8 at width 60, where da2/dmu = 0.33: 5e-10 in mu relative).
class LongWaveAdapter : public TracedAdapter {
 public:
  // secant: dF/d(ln mu) for Newton from the last two residuals (the first step from
  // state.a2_lnmu), not from the second-order AD: the exact derivative costs five expansions
  // (20 ms against 4 ms at N = 64), and Newton needs a slope, not an exact one. Without a
  // finite state.a2_lnmu the adapter is exact.
  LongWaveAdapter(PencilCache& cache, std::vector<double> p, int along, int mu, LongWaveState& state, bool secant = false);
  int size() const override { return 1; }
  Eigen::Vector3d full(const Eigen::VectorXd& x) const override { return Eigen::Vector3d(0, 0, std::exp(x(0))); }
  Eigen::VectorXd reduced(const Eigen::Vector3d& z) const override { return Eigen::VectorXd::Constant(1, std::log(z(2))); }
  bool residual(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::VectorXd& f) const override;
  bool jacobian(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::MatrixXd& J) const override;
  bool secant() const { return secant_; }
  bool parameter_derivative(const Eigen::VectorXd& x, const std::vector<double>& p, int k, Eigen::VectorXd& d) const override;
  // dF/dp_k for every k in ks at once (one pass of the second-order AD for those not yet known
  // at x): d[j] for ks[j].
  bool parameter_derivatives(const Eigen::VectorXd& x, const std::vector<double>& p, const std::vector<int>& ks,
                             std::vector<double>& d) const;

 private:
  std::vector<double> at(const std::vector<double>& p, double mu) const {
    std::vector<double> q = p_;
    q[along_] = p[along_];
    q[mu_] = mu;
    return q;
  }
  // The expansion at parameters q (on the branch of anchor_, state_ updated as expand_from
  // does), or null where refused. Newton asks for F and then for dF/dmu at the same x: the last
  // expansion is kept, keyed by value by what it is a function of (q and the base state there;
  // the grid, the class and anchor_ are the adapter's own), with the derivatives asked there.
  struct Memo {
    std::vector<double> q;
    Eigen::VectorXd x;
    std::shared_ptr<const LongWaveSeries> series;  // null: refused (another branch)
    LongWaveState state;
    std::map<int, double> da2;
    bool valid = false;
  };
  Memo& expansion_at(const std::vector<double>& q) const;
  // Residual differences below this (F is a2 scaled to unit slope in ln mu) do not make a
  // secant: a2's round-off is about 1e-10 of F.
  static constexpr double kSecantFloor = 1e-7;
  // The last two distinct residual evaluations (x, F), for the secant slope.
  struct Sample {
    double x = NAN, f = NAN;
  };
  mutable Sample last_, before_;
  bool secant_ = false;
  PencilCache& cache_;
  std::vector<double> p_;
  int mu_;
  LongWaveState& state_;
  const LongWaveState anchor_;  // the state at the solve's start, whose null branch every iterate keeps
  double scale_ = 1;
  mutable Memo memo_;
};

}  // namespace nc::tracing
