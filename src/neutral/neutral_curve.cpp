#include "neutral/neutral/neutral_curve.hpp"

#include <cmath>
#include <ctime>
#include <memory>
#include <sstream>
#include <thread>

#include "neutral/continuation/arclength.hpp"
#include "neutral/core/parallel_cases.hpp"
#include "neutral/core/work_counters.hpp"
#include "neutral/stability/long_wave.hpp"
#include "neutral/stability/mode_follower.hpp"

namespace nc {
namespace {

enum class Kind { FiniteK, LongWave };
constexpr int kHumpLeavesZero = -2;  // crossing_: a4 turned positive on the long-wave branch
// crossing_: a competitor was lost at the row just accepted; an audit there finds it again.
constexpr int kAuditHere = -3;
// crossing_: the traced branch turned back in `along` after the last row (a fold): the
// boundary cannot follow it, so another mode must be unstable there, which an audit finds.
constexpr int kFold = -4;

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
  LongWaveExpansion expand(const Pencil& P) {
    const LongWaveExpansion e = long_wave_expansion(P, 4, q0.size() ? &q0 : nullptr, null_dimension);
    q0 = e.q[0];
    null_dimension = e.null_dimension;
    c1 = e.c1;
    a4 = e.a4;
    return e;
  }
  // The expansion at P on the branch of `from` (its q0), into *this; false where that branch is
  // not clearly one of L0's null vectors there. The granular pencils have two (the mass mode's
  // and another, with w1 near it); the largest overlap with q0 between consecutive accepted
  // long-wave points was 0.964-0.9996 (e_w = 1, N = 40, after the A -> long-wave switch),
  // while a line-search iterate 40% away in width had 0.856 with the other branch, whose a2
  // root the Newton then converged to (kinematic speed 3.87 for 8.2, a false boundary).
  bool expand_from(const LongWaveState& from, const Pencil& P, LongWaveExpansion& e) {
    LongWaveState s = from;
    e = s.expand(P);
    if (e.null_dimension > 1 && from.q0.size() && e.overlap < 0.9) return false;
    *this = s;
    return true;
  }
};

// The long-wave neutral condition a2(along, mu) = 0 exactly (the K^2 coefficient of the mass
// mode's growth, by its regular expansion in K): x = (ln mu), solved by Newton at fixed `along`
// (trace_long_wave_to); ln mu makes the steep stretch near a switch (65 -> 39 over 0.005 in
// nubar) as long as the rest. da2/dmu moves the base state along its tangent (one assembly).
// F = a2 / scale with scale = |da2/dmu| mu at the branch's start:
// F is then the relative error of mu, and a tolerance on it one on the width (a2 itself has a
// round-off floor near 1e-8 at width 60, where da2/dmu = 0.33: 5e-10 in mu relative).
class LongWaveAdapter : public TracedAdapter {
 public:
  LongWaveAdapter(PencilCache& cache, std::vector<double> p, int along, int mu, LongWaveState& state)
      : TracedAdapter(cache.problem(), along), cache_(cache), p_(std::move(p)), mu_(mu), state_(state), anchor_(state) {
    Eigen::VectorXd d;
    if (parameter_derivative(reduced(Eigen::Vector3d(0, 0, p_[mu_])), p_, mu_, d) && d(0) != 0)
      scale_ = std::abs(d(0) * p_[mu_]) * scale_;
  }
  int size() const override { return 1; }
  Eigen::Vector3d full(const Eigen::VectorXd& x) const override { return Eigen::Vector3d(0, 0, std::exp(x(0))); }
  Eigen::VectorXd reduced(const Eigen::Vector3d& z) const override { return Eigen::VectorXd::Constant(1, std::log(z(2))); }
  bool residual(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::VectorXd& f) const override {
    if (!trusted(x, p)) return false;
    try {
      f.resize(1);
      LongWaveExpansion e;
      if (!state_.expand_from(anchor_, cache_.class_pencil(at(p, full(x)(2)), Symmetry::Symmetric).pencil, e)) {
        last_refusal_ = "the long-wave branch is not clearly the one of the solve's start there";
        return false;
      }
      f(0) = e.a2 / scale_;
      return std::isfinite(f(0));
    } catch (const std::exception& ex) {
      last_refusal_ = ex.what();
      return false;
    }
  }
  bool jacobian(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::MatrixXd& J) const override {
    Eigen::VectorXd d;
    if (!parameter_derivative(x, p, mu_, d)) return false;
    J = d * full(x)(2);  // dF/d(ln mu)
    return true;
  }
  // da2/dp_k: the base state moved along its tangent in p_k (one assembly), one-sided.
  bool parameter_derivative(const Eigen::VectorXd& x, const std::vector<double>& p, int k, Eigen::VectorXd& d) const override {
    if (!trusted(x, p)) return false;
    try {
      const std::vector<double> q = at(p, full(x)(2));
      LongWaveExpansion e;
      if (!state_.expand_from(anchor_, cache_.class_pencil(q, Symmetry::Symmetric).pencil, e)) return false;
      const double a2 = e.a2;
      const double h = 1e-7 * std::max(1.0, std::abs(q[k]));
      LongWaveState probe = state_;
      const double a2h = probe.expand(cache_.moved_class_pencil(q, Symmetry::Symmetric, k, h).pencil).a2;
      d = Eigen::VectorXd::Constant(1, (a2h - a2) / h / scale_);
      return std::isfinite(d(0));
    } catch (const std::exception& ex) {
      last_refusal_ = ex.what();
      return false;
    }
  }

 private:
  std::vector<double> at(const std::vector<double>& p, double mu) const {
    std::vector<double> q = p_;
    q[along_] = p[along_];
    q[mu_] = mu;
    return q;
  }
  PencilCache& cache_;
  std::vector<double> p_;
  int mu_;
  LongWaveState& state_;
  const LongWaveState anchor_;  // the state at the solve's start, whose null branch every iterate keeps
  double scale_ = 1;
};

// A branch that is not traced: followed at every traced point by its own small Newton.
struct Competitor {
  Kind kind = Kind::FiniteK;
  FollowedMode mode;  // finite K (long wave: only its class, S)
  LongWaveState lw;   // long wave
  double value = 0;   // its growth at the last point (long wave: a2)
  // Where it was last evaluated, and how fast its growth changed along the curve there (finite
  // K): a competitor far from neutral is looked at only every few rows (Tracer::due).
  double seen_at = NAN, rate = NAN;
  // A hump born after the audit the trace restarts from is followed only from where it was
  // found stable (NaN: everywhere).
  double active_from = NAN;
  std::vector<double> p;  // where mode was last evaluated (empty: not yet)
};

// The traced branch: its bordered system on the shared cache and its neutral point.
struct Branch {
  Kind kind = Kind::FiniteK;
  Symmetry symmetry = Symmetry::Symmetric;
  std::unique_ptr<NeutralSystem> ns;  // finite K
  LongWaveState lw;                   // long wave
  Eigen::Vector3d z;  // omega, K, mu (long wave: 0, 0, mu)
  bool long_wave() const { return kind == Kind::LongWave; }
};

// Illinois regula falsi on a root bracketed by f(lo) <= 0 < f(hi): one evaluation a step, the
// end kept twice in a row has its value halved (superlinear, and it never stalls on one side).
struct IllinoisBracket {
  double lo, hi, flo, fhi;
  int side = 0;
  double next() const { return (lo * fhi - hi * flo) / (fhi - flo); }
  double fraction(double m) const { return (m - lo) / (hi - lo); }
  // True if m replaced hi.
  bool update(double m, double fm) {
    if (fm > 0) {
      hi = m, fhi = fm;
      if (side == 1) flo *= 0.5;
      side = 1;
      return true;
    }
    lo = m, flo = fm;
    if (side == -1) fhi *= 0.5;
    side = -1;
    return false;
  }
};

Competitor finite_competitor(const FollowedMode& f) {
  Competitor c;
  c.mode = f;
  c.value = f.growth();
  return c;
}

bool same_hump(Symmetry a, double Ka, Symmetry b, double Kb) {
  return a == b && std::abs(std::log(Ka / Kb)) < std::log(1.35);
}

// What the trace was at an audit that passed: where it restarts if a later audit finds a
// switch it missed.
struct Snapshot {
  double along;
  Kind kind;
  Symmetry symmetry;
  Eigen::Vector3d z;
  Eigen::VectorXcd right, left;  // the branch's borders (finite K)
  LongWaveState lw;              // (long wave)
  std::vector<Competitor> comps;
  size_t rows, switches;
  int branch_id;
};

// Adds the process CPU time of its scope to a phase total (nested scopes of one phase count once).
class PhaseClock {
 public:
  explicit PhaseClock(double& total) : total_(total), start_(std::clock()), outer_(depth()++ == 0) {}
  ~PhaseClock() {
    --depth();
    if (outer_) total_ += double(std::clock() - start_) / CLOCKS_PER_SEC;
  }

 private:
  static int& depth() {
    static thread_local int d = 0;
    return d;
  }
  double& total_;
  std::clock_t start_;
  bool outer_;
};

class Tracer {
 public:
  Tracer(const PdeProblem& problem, const Grid& grid, std::vector<double> p, const TraceOptions& o)
      : problem_(problem), grid_(grid), p_(std::move(p)), o_(o), plane_(trace_plane(problem, o)), cache_(std::make_shared<PencilCache>(problem, grid)) {
    // Half the grid's N did not resolve the antisymmetric hump near K = 5 at (0.235, 45) of
    // figure 6 (N = 64): three quarters did.
    int Na = o.audit_N > 0 ? o.audit_N : std::max(24, 3 * grid.N / 4);
    Na += Na % 2;
    audit_grid_ = grid.method == Method::Chebyshev ? make_chebyshev_grid(Na) : make_fd_grid(Na, grid.fd_order);
  }

  NeutralCurve run();

 private:
  void trace();
  std::vector<double> at(double along, double mu) const {
    std::vector<double> p = p_;
    p[plane_.along] = along;
    p[plane_.mu] = mu;
    return p;
  }
  const std::string& along_name() const { return names_[plane_.along]; }
  const std::string& mu_name() const { return names_[plane_.mu]; }

  // Dense scan at p: every hump (interior local maximum over K of the least stable resolved
  // mode, per class, and a growing end at K_max) refined on the fine grid into a followed mode.
  std::vector<FollowedMode> humps(const std::vector<double>& p);
  // any_mode: set to whether the scan resolved any mode at all (a long-wave stretch has modes
  // but no hump).
  std::vector<FollowedMode> humps_on(const Grid& g, const std::vector<double>& p, bool* any_mode = nullptr);
  // c's growth at p, followed from where it was last evaluated (in sub-steps where one step
  // loses it); false (c unchanged) if it is lost.
  bool evaluate(Competitor& c, const std::vector<double>& p);
  bool evaluate_once(Competitor& c, const std::vector<double>& p);
  Competitor long_wave_competitor(const std::vector<double>& p);
  // The humps of a scan at p as competitors, and the long-wave mass mode if p has one.
  std::vector<Competitor> competitors(const std::vector<FollowedMode>& found, const std::vector<double>& p);
  bool neutral_point(Branch& b, double along, Eigen::Vector3d& z, std::string* why = nullptr);
  Branch promote(const Competitor& c, double along, const Eigen::Vector3d& guess);
  Competitor demote(const Branch& b) const;
  void first_point();
  // c, known at mu = from (at along_), followed to mu = to < from in steps of at most 4% of
  // from, halved where it is lost; false (c unchanged) if even 1e-4 steps lose it.
  bool follow_down(Competitor& c, double from, double to);
  // The neutral point of c (unstable at mu = hi, at along_) in [floor, hi], into b.
  bool root_below(Competitor c, double hi, double floor, Branch& b);
  bool march_at(double mu);
  // Traces from along_ to `end`; true if it got there, false on a crossing (crossing_ set) or a
  // failure (curve_.message set).
  bool trace_to(double end);
  bool trace_long_wave_to(double end);
  // d ln mu / d along on the long-wave branch at (along, mu) (NaN: unknown); da2/dmu into *a2_mu.
  double long_wave_slope(double along, double mu, double* a2_mu = nullptr);
  bool accept_row(double a, const Eigen::Vector3d& z);
  // born: a0 is where competitor j was found stable on the chord after the last row.
  bool switch_between(double a0, const Eigen::Vector3d& z0, double a1, const Eigen::Vector3d& z1, int j, bool born = false);
  bool hump_leaves_zero(double a0, const Eigen::Vector3d& z0, double a1, const Eigen::Vector3d& z1);
  bool audit();
  // c, known at row b, followed back along the chord to row a, steps halved where it is lost:
  // Stable where it first is (its `along` in where; c there), else Reached (c at a) or Lost.
  enum class Walk { Reached, Stable, Lost };
  Walk walk_back(Competitor& c, const CurvePoint& a, const CurvePoint& b, double& where);
  void row(double along, const Eigen::Vector3d& z);
  void snapshot();  // the trace's state now, for a restart from here
  void restore(size_t s);  // the trace back to snapshots_[s], the later rows discarded
  bool due(const Competitor& c, double along) const;
  double next_chunk_end(double along) const;  // the next point of the audit grid from + k chunk
  // c, whose warm state from its last evaluation was too far for the follow to the point p,
  // followed over the rows that skipped it, then to p; false (c unchanged) if that fails too.
  bool follow_over_skipped_rows(Competitor& c, const std::vector<double>& p);
  size_t first_row_after(double along) const;  // the index of the first row beyond `along` (rows.size() if none)
  // A follow over skipped rows that changed the growth far beyond its rate: it converged to
  // another mode (seen on figure 6: an A hump at growth -0.16 "followed" to one at -19.8).
  bool jumped(const Competitor& seen, const Competitor& now, double along) const;
  // Competitor j, evaluated at the row at `along` after rows that skipped it (due), is unstable:
  // true if it already was at one of them; the trace is then back at the row before that one,
  // with j's crossing to be solved from there.
  bool crossed_while_skipped(size_t j, const Competitor& last_seen);
  void say(const std::string& line) {
    if (o_.progress) o_.progress(line);
  }
  void tell(TraceEvent e) {
    if (o_.on_update) o_.on_update(curve_, e);
  }

  const PdeProblem& problem_;
  const Grid& grid_;
  std::vector<double> p_;
  const TraceOptions& o_;
  const TracePlane plane_;
  std::shared_ptr<PencilCache> cache_;
  Grid audit_grid_;
  std::vector<std::string> names_ = [&] {
    std::vector<std::string> n;
    for (const auto& i : problem_.parameters()) n.push_back(i.name);
    return n;
  }();
  NeutralCurve curve_;
  Branch br_;
  int branch_id_ = 0;
  std::vector<Competitor> comps_;
  std::vector<Competitor> at_last_row_;  // comps_ as they were at the last accepted row
  double along_ = 0;
  // One per audit passed and per accepted row, oldest first: an audit that finds a missed hump
  // restarts from the last row where that hump was stable, not from the audit before it.
  std::vector<Snapshot> snapshots_;
  int restores_ = 0;
  bool restored_ = false;  // the last audit traced again from an earlier one
  int crossing_ = -1;     // competitor that turned unstable in the last trace_to
  double cross_along_ = 0;
  Eigen::Vector3d cross_z_;
};

std::vector<FollowedMode> Tracer::humps_on(const Grid& g, const std::vector<double>& p, bool* any_mode) {
  const StabilityPoint pt(problem_, g, p, true);
  const DispersionRelation& d = pt.dispersion();
  const auto& Ks = o_.K_grid;
  const size_t n = Ks.size();
  // The two classes on the two cores: each its own spectra over the K grid (the dispersion
  // relation is read-only here).
  struct ClassScan {
    std::vector<Mode> best;
    std::vector<double> gr;
    Mode unresolved;
  };
  ClassScan scans[2];
  auto scan = [&](int c) {
    const Symmetry s = c ? Symmetry::Antisymmetric : Symmetry::Symmetric;
    ClassScan& sc = scans[c];
    sc.best.resize(n);
    sc.gr.assign(n, -HUGE_VAL);
    sc.unresolved.omega = cd(-HUGE_VAL, 0);
    for (size_t k = 0; k < n; ++k) {
      const auto m = d.modes(Ks[k], s, 1, false, &sc.unresolved);
      if (!m.empty()) sc.best[k] = m[0], sc.gr[k] = m[0].growth();
    }
  };
  // --threads 1 (case_threads): one thread, e.g. one rank per core under mpirun.
  if (case_threads() > 1) {
    std::thread other(scan, 1);
    scan(0);
    other.join();
  } else {
    scan(0);
    scan(1);
  }
  std::vector<std::pair<Symmetry, Mode>> found;
  Mode unresolved;
  unresolved.omega = cd(-HUGE_VAL, 0);
  double top = -HUGE_VAL;
  if (any_mode) *any_mode = false;
  for (int c = 0; c < 2; ++c) {
    const Symmetry s = c ? Symmetry::Antisymmetric : Symmetry::Symmetric;
    const auto& gr = scans[c].gr;
    if (scans[c].unresolved.growth() > unresolved.growth()) unresolved = scans[c].unresolved;
    for (size_t k = 0; k < n; ++k) top = std::max(top, gr[k]);
    if (any_mode && top > -HUGE_VAL) *any_mode = true;
    for (size_t k = 0; k < n; ++k) {
      if (!std::isfinite(gr[k])) continue;
      const bool interior = k > 0 && k + 1 < n && gr[k] >= gr[k - 1] && gr[k] >= gr[k + 1];
      const bool high_end = k + 1 == n && n > 1 && gr[k] > gr[k - 1];
      if (interior || high_end) found.push_back({s, scans[c].best[k]});
    }
  }
  // A growing physical mode the grid resolves only to 1e-2 and that grows faster than every
  // resolved one would change the answer: the point is unresolved on this grid, not stable.
  if (unresolved.growth() > 0 && unresolved.growth() > top)
    throw SolveError("unresolved: at K = " + std::to_string(unresolved.K) + " a growing " +
                     std::string(1, symmetry_code(unresolved.symmetry)) + " mode (Re Omega = " +
                     std::to_string(unresolved.growth()) + ") is not resolved to the spurious-mode tolerance on " +
                     g.describe() + " and grows faster than every resolved mode (" + std::to_string(top) +
                     "); increase discretization.N");
  ++curve_.safety_checks;
  // Each hump on the fine grid: the eigenpair nearest the scan's, then its maximum over K.
  std::vector<FollowedMode> out;
  for (const auto& [s, m] : found) {
    const ClassPencil& cp = cache_->class_pencil(p, s);
    Eigenpair e;
    if (!nearest_eigenpair(cp.pencil, m.K, m.omega, e)) continue;
    FollowedMode f;
    f.symmetry = s;
    f.K = m.K;
    f.omega = e.omega;
    f.right = e.right;
    f.left = e.left;
    const FollowResult r = follow_to_maximum(cp.pencil, f, 1e-10, 30, o_.long_wave_K);
    curve_.competitor_solves += r.solves;
    if (!r.converged) continue;  // its maximum left for K -> 0: the long-wave competitor's
    bool dup = false;
    for (const auto& q : out) dup = dup || (q.symmetry == s && std::abs(q.K - f.K) < 1e-4 * f.K);
    if (!dup) out.push_back(f);
  }
  return out;
}

std::vector<FollowedMode> Tracer::humps(const std::vector<double>& p) {
  const PhaseClock clock(curve_.scan_cpu);
  try {
    bool any_mode = false;
    auto h = humps_on(audit_grid_, p, &any_mode);
    if (!h.empty() || any_mode) return h;
    // nothing resolved at the coarse resolution (a wide channel): the fine grid decides
  } catch (const SolveError&) {
    // unresolved at the coarse resolution: the fine grid decides
  }
  return humps_on(grid_, p);
}

std::vector<Competitor> Tracer::competitors(const std::vector<FollowedMode>& found, const std::vector<double>& p) {
  std::vector<Competitor> out;
  for (const auto& f : found) out.push_back(finite_competitor(f));
  try {
    out.push_back(long_wave_competitor(p));
  } catch (const std::exception&) {
    // no mass mode (no conserved quantity, or not resolved): no long-wave competitor
  }
  return out;
}

Competitor Tracer::long_wave_competitor(const std::vector<double>& p) {
  const PhaseClock clock(curve_.scan_cpu);
  Competitor c;
  c.kind = Kind::LongWave;
  c.mode.symmetry = Symmetry::Symmetric;
  // The mass mode among the resolved modes at a small K (the resolution check rejects the
  // grid's own Omega(0) = 0 modes): its eigenvector chooses the expansion's branch.
  const StabilityPoint pt(problem_, grid_, p, true);
  const double K = 1e-3;
  const auto modes = pt.dispersion().modes(K, Symmetry::Symmetric, 8);
  const Mode* mass = nullptr;
  for (const auto& m : modes)
    if (!mass || std::abs(m.omega) < std::abs(mass->omega)) mass = &m;
  if (!mass || std::abs(mass->omega) > 1e3 * K) throw SolveError("no mass mode (Omega -> 0 as K -> 0) among the resolved symmetric modes");
  Eigenpair e;
  if (!nearest_eigenpair(pt.dispersion().pencil(Symmetry::Symmetric).pencil, K, mass->omega, e))
    throw SolveError("no mass mode at K = 0.001");
  c.lw.q0 = e.right;
  c.value = c.lw.expand(cache_->class_pencil(p, Symmetry::Symmetric).pencil).a2;
  return c;
}

// A hump followed across a long step (LOCA's steps move the width by up to a half) was lost
// and, kept stale, never warned again (figure 6 from nubar 0.23, N = 48: the A hump near
// K = 4.9, lost in one step from 0.2388 to 0.2471; in shorter ones it is found unstable at
// 0.2471, and the S -> A switch at 0.2451 with it). Where one step loses it, the straight
// segment in the parameters from where it was last known is walked in steps halved down to
// 1/64 of it.
bool Tracer::evaluate(Competitor& c, const std::vector<double>& p) {
  if (evaluate_once(c, p)) return true;
  if (c.p.size() != p.size()) return false;
  const std::vector<double> from = c.p;
  Competitor d = c;
  double t = 0, h = 0.5;
  while (t < 1) {
    if (h < 1.0 / 64) return false;
    const double s = std::min(1.0, t + h);
    std::vector<double> q = from;
    for (size_t k = 0; k < q.size(); ++k) q[k] += s * (p[k] - from[k]);
    if (s == 1) q = p;
    Competitor e = d;
    bool ok = false;
    try {
      ok = evaluate_once(e, q);
    } catch (const SolveError&) {
      // no base state there: as lost, a shorter step
    }
    if (!ok) {
      h *= 0.5;
      continue;
    }
    d = e, t = s;
  }
  c = d;
  return true;
}

bool Tracer::evaluate_once(Competitor& c, const std::vector<double>& p) {
  const PhaseClock clock(curve_.competitor_cpu);
  const ClassPencil& cp = cache_->class_pencil(p, c.mode.symmetry);
  if (c.kind == Kind::LongWave) {
    try {
      LongWaveExpansion e;
      LongWaveState s;
      if (!s.expand_from(c.lw, cp.pencil, e) || !std::isfinite(e.a2)) return false;
      c.lw = s;
      c.value = e.a2;
      c.p = p;
      return true;
    } catch (const std::exception&) {
      return false;
    }
  }
  // A maximum that moves by half its K in one step is another hump (the followed one has
  // merged into it or died): lost, not moved, and not followed further.
  auto follow = [&](FollowedMode& m) {
    const FollowResult r = follow_to_maximum(cp.pencil, m, 1e-10, 30, o_.long_wave_K, 1.5, true);
    curve_.competitor_solves += r.solves;
    return r;
  };
  FollowedMode m = c.mode;
  FollowResult r = follow(m);
  if (!r.converged && !r.left_window && r.message.find("long-wave") == std::string::npos) {
    // The warm eigenvectors were too far (a long step): the eigenpair nearest the last
    // eigenvalue at the last K from one dense solve, then the same Newton.
    Eigenpair e;
    if (!nearest_eigenpair(cp.pencil, c.mode.K, c.mode.omega, e)) return false;
    m = c.mode;
    m.omega = e.omega;
    m.right = e.right;
    m.left = e.left;
    r = follow(m);
  }
  if (!r.converged || std::abs(std::log(m.K / c.mode.K)) > std::log(1.5)) return false;
  c.mode = m;
  c.value = m.growth();
  c.p = p;
  return true;
}

bool Tracer::neutral_point(Branch& b, double along, Eigen::Vector3d& z, std::string* why) {
  if (b.kind == Kind::FiniteK) {
    b.ns->set_parameter(plane_.along, along);
    const NeutralPoint np = b.ns->solve(z);
    if (!np.converged) {
      if (!np.residuals.empty()) curve_.last_residual = np.residuals.back();
      if (why) *why = np.message;
      return false;
    }
    z = Eigen::Vector3d(np.omega, np.K, np.mu);
    return true;
  }
  LongWaveAdapter lw(*cache_, at(along, z(2)), plane_.along, plane_.mu, b.lw);
  // Iterates within half of the guess's mu, as the finite-K Newton's steps: a step beyond is
  // refused before any base state is solved there (the line search halves it). Unguarded, a
  // step in ln mu went to width 3e-14 (e_w = 1, e_p = 0.93, N = 40, nubar 0.315) and the
  // cache then warm-started every later state from the base state solved there.
  lw.set_trust(along, z(2), 0);
  Eigen::VectorXd x = lw.reduced(z);
  const NewtonResult r = solve_newton(lw, x, at(along, z(2)), NewtonOptions{1e-10, 1e-8, 30});
  if (!r.converged) {
    curve_.last_residual = r.residual;
    if (why) *why = "long-wave neutral point (a2 = 0): " + r.message + (lw.last_refusal().empty() ? "" : " (" + lw.last_refusal() + ")");
    return false;
  }
  z = lw.full(x);
  return true;
}

Branch Tracer::promote(const Competitor& c, double along, const Eigen::Vector3d& guess) {
  Branch b;
  b.kind = c.kind;
  b.symmetry = c.mode.symmetry;
  if (c.kind == Kind::LongWave) {
    b.lw = c.lw;
    b.z = Eigen::Vector3d(0, 0, guess(2));
    return b;
  }
  b.ns = std::make_unique<NeutralSystem>(cache_, at(along, guess(2)), plane_.mu, b.symmetry);
  b.ns->set_borders(c.mode.right, c.mode.left);
  b.z = guess;
  return b;
}

Competitor Tracer::demote(const Branch& b) const {
  Competitor c;
  c.kind = b.kind;
  c.mode.symmetry = b.symmetry;
  c.value = 0;
  if (b.long_wave()) {
    c.lw = b.lw;
    return c;
  }
  c.mode.K = b.z(1);
  c.mode.omega = cd(0, b.z(0));
  c.mode.right = b.ns->right_border();
  c.mode.left = b.ns->left_border();
  return c;
}

void Tracer::snapshot() {
  snapshots_.push_back({along_, br_.kind, br_.symmetry, br_.z, br_.ns ? br_.ns->right_border() : Eigen::VectorXcd(),
                        br_.ns ? br_.ns->left_border() : Eigen::VectorXcd(), br_.lw, comps_, curve_.points.size(),
                        curve_.switches.size(), branch_id_});
}

void Tracer::restore(size_t s) {
  const Snapshot& snap = snapshots_[s];
  curve_.points.resize(snap.rows);
  curve_.switches.resize(snap.switches);
  branch_id_ = snap.branch_id;
  along_ = snap.along;
  comps_ = snap.comps;
  br_.kind = snap.kind;
  br_.symmetry = snap.symmetry;
  br_.z = snap.z;
  br_.lw = snap.lw;
  br_.ns.reset();
  if (snap.kind == Kind::FiniteK) {
    br_.ns = std::make_unique<NeutralSystem>(cache_, at(snap.along, snap.z(2)), plane_.mu, snap.symmetry);
    br_.ns->set_borders(snap.right, snap.left);
  }
  snapshots_.resize(s + 1);
  tell(TraceEvent::Discard);
}

void Tracer::row(double along, const Eigen::Vector3d& z) {
  curve_.points.push_back({along, z(2), z(1), z(0), br_.symmetry, branch_id_, br_.long_wave(),
                           br_.long_wave() ? br_.lw.c1 : -z(0) / z(1)});
  curve_.last_residual = NAN;
  tell(TraceEvent::Row);
}

// The first point. Every hump of a dense scan at (from, mu_max) and the long-wave mass mode
// become competitors; all are followed down in mu (15% a step, shared base states) until every
// one is stable; each that was unstable at the step above has its own critical mu there (its
// followed growth's root, then its bordered Newton), and the smallest is the boundary.
bool Tracer::follow_down(Competitor& c, double from, double to) {
  Competitor d = c;
  double m = from, step = 0.04 * from;
  while (m > to) {
    Competitor e = d;
    const double next = std::max(to, m - step);
    if (evaluate(e, at(along_, next))) d = e, m = next;
    else if ((step *= 0.5) < 1e-4 * from) return false;
  }
  c = d;
  return true;
}

void Tracer::first_point() {
  along_ = o_.from;
  double mu = o_.mu_max;
  std::vector<FollowedMode> found;
  for (;;) {
    try {
      found = humps(at(along_, mu));
      break;
    } catch (const SolveError& e) {
      // The widest channel may need a resolution the boundary itself does not: look narrower.
      if (mu * 0.8 < o_.mu_min) throw;
      mu *= 0.8;
    }
  }
  comps_ = competitors(found, at(along_, mu));
  auto any_unstable = [&] {
    for (const auto& c : comps_)
      if (c.value > 0) return true;
    return false;
  };
  if (!any_unstable() && !march_at(mu)) return;  // stable below mu over the whole range: no rows
  std::vector<Competitor> upper;
  double mu_hi = mu;
  for (;;) {
    upper = comps_;
    mu_hi = mu;
    mu *= 0.85;
    if (mu < o_.mu_min) {
      std::ostringstream m;
      m << "still unstable at " << mu_name() << " = " << mu_hi << " (" << along_name() << " = " << along_ << "): lower mu_min";
      throw SolveError(m.str());
    }
    const auto p = at(along_, mu);
    std::vector<Competitor> kept;
    bool lost = false;
    for (auto& c : comps_) {
      if (evaluate(c, p) || follow_down(c, mu_hi, mu)) kept.push_back(c);
      else lost = lost || c.kind == Kind::FiniteK;
    }
    if (lost) {
      // A hump not followed across the step (it moved or merged): the humps here, by a scan.
      std::vector<Competitor> rescanned;
      for (const auto& c : kept)
        if (c.kind == Kind::LongWave) rescanned.push_back(c);
      for (const auto& f : humps(p)) rescanned.push_back(finite_competitor(f));
      kept = rescanned;
    }
    comps_ = kept;
    if (!any_unstable()) break;
  }
  // Root of each competitor unstable at mu_hi, in [mu, mu_hi]; the smallest is the boundary.
  double best = HUGE_VAL;
  int best_j = -1;
  Branch best_branch;
  for (size_t j = 0; j < upper.size(); ++j) {
    if (upper[j].value <= 0) continue;
    Branch b;
    if (root_below(upper[j], mu_hi, mu, b) && b.z(2) < best) best = b.z(2), best_j = static_cast<int>(j), best_branch = std::move(b);
  }
  if (best_j < 0) throw SolveError("no competitor's neutral point converged between " + mu_name() + " = " +
                                   std::to_string(mu) + " and " + std::to_string(mu_hi));
  // The others at the boundary point, each followed down from mu_hi in steps of at most 4%.
  std::vector<Competitor> rest;
  for (size_t j = 0; j < upper.size(); ++j) {
    if (static_cast<int>(j) == best_j) continue;
    Competitor c = upper[j];
    if (follow_down(c, mu_hi, best)) rest.push_back(c);
  }
  // A hump born between mu_max and the boundary and never scanned, unstable just below it,
  // has its own root lower (seen: e_p = 0.9, N = 48, nubar 0.24: the A root at 35.05 with an
  // S hump near K = 0.56 unstable at 35.0, born below 36.8 where the descent had no scan).
  // The scan on the stable side finds every hump there; an unstable one is rooted, and the
  // smallest root wins, until the scan finds none.
  for (int pass = 0;; ++pass) {
    const double below = best * (1.0 - o_.stable_side);
    std::vector<Competitor> born;
    for (const auto& f : humps(at(along_, below))) {
      if (best_branch.kind == Kind::FiniteK && same_hump(best_branch.symmetry, best_branch.z(1), f.symmetry, f.K)) continue;
      if (!(f.growth() > 0)) continue;
      // Unstable below the boundary: a competitor at this hump, if any, was lost or stale.
      for (size_t k = rest.size(); k-- > 0;)
        if (rest[k].kind == Kind::FiniteK && same_hump(rest[k].mode.symmetry, rest[k].mode.K, f.symmetry, f.K)) rest.erase(rest.begin() + k);
      born.push_back(finite_competitor(f));
    }
    if (born.empty()) break;
    if (pass == 3) throw SolveError("the first boundary point keeps moving down as scans find new unstable humps");
    double lowest = HUGE_VAL;
    Branch lowest_branch;
    for (const auto& c : born) {
      Branch b;
      if (root_below(c, below, mu, b) && b.z(2) < lowest) lowest = b.z(2), lowest_branch = std::move(b);
    }
    if (!(lowest < best)) break;  // no root converged below: the scan's humps are the traced one's
    // The old best becomes a competitor at the new point, with the others.
    Competitor old = demote(best_branch);
    if (follow_down(old, best, lowest)) rest.push_back(old);
    for (auto& c : rest)
      if (c.kind == Kind::FiniteK) follow_down(c, best, lowest);
    best = lowest;
    best_branch = std::move(lowest_branch);
  }
  br_ = std::move(best_branch);
  comps_ = rest;
  row(along_, br_.z);
}

bool Tracer::root_below(Competitor c, double hi, double floor, Branch& b) {
  // Followed down from hi in steps of at most 4% (halved where it is not followed) until it
  // is stable: its own bracket; then Illinois on its followed growth, then its bordered Newton.
  double fhi = c.value, lo = hi, flo = fhi, step = 0.04 * hi;
  while (flo > 0 && lo > floor && step > 1e-4 * hi) {
    Competitor d = c;
    const double next = std::max(floor, lo - step);
    if (!evaluate(d, at(along_, next))) {
      step *= 0.5;
      continue;
    }
    hi = lo, fhi = flo, c = d;
    lo = next, flo = d.value;
  }
  if (!(flo <= 0)) return false;
  IllinoisBracket br{lo, hi, flo, fhi};
  for (int it = 0; it < 40 && br.hi - br.lo > 1e-4 * br.hi; ++it) {
    const double m = br.next();
    if (!evaluate(c, at(along_, m))) break;
    br.update(m, c.value);
  }
  const double guess_mu = br.lo - br.flo * (br.hi - br.lo) / (br.fhi - br.flo);
  if (!evaluate(c, at(along_, guess_mu))) return false;
  Eigen::Vector3d z(c.mode.omega.imag(), c.mode.K, guess_mu);
  b = promote(c, along_, z);
  if (!neutral_point(b, along_, z)) return false;
  b.z = z;
  return true;
}

// The checks at an accepted point (along a, neutral at z). Competitors: one unstable there
// ends the run; of several, the one whose growth crossed zero first between the last row and
// this one (linear in `along`). True if the trace stops there (crossing_, cross_along_,
// cross_z_ set); otherwise the point is the next row.
// A competitor whose growth is far below zero is not followed at every row: it is looked at
// again once the trace has gone half the distance its growth, changing at its last rate, would
// need to reach zero, and at least every quarter chunk. On figure 6 three quarters of the
// evaluations were of humps at growth -0.3 to -30 whose sign could not change for many rows.
bool Tracer::due(const Competitor& c, double along) const {
  if (c.kind != Kind::FiniteK || !std::isfinite(c.seen_at) || !std::isfinite(c.rate) || c.value >= 0) return true;
  // Every competitor at a chunk end, where an audit may follow: a crossing it would find there
  // is cheaper solved from the rows than restarted from a snapshot.
  const double k = (along - o_.from) / o_.chunk;
  if (std::abs(k - std::round(k)) < 1e-9 || std::abs(along - o_.to) < 1e-12) return true;
  const double gap = std::abs(along - c.seen_at);
  return gap >= 0.25 * o_.chunk || 2 * gap * c.rate >= -c.value;
}

bool Tracer::jumped(const Competitor& seen, const Competitor& now, double along) const {
  if (!std::isfinite(seen.rate) || curve_.points.empty() || std::abs(curve_.points.back().along - seen.seen_at) < 1e-12) return false;
  return std::abs(now.value - seen.value) > 4 * seen.rate * std::abs(along - seen.seen_at) + 0.05 * (1 + std::abs(seen.value));
}

bool Tracer::follow_over_skipped_rows(Competitor& c, const std::vector<double>& p) {
  if (!std::isfinite(c.seen_at)) return false;
  Competitor w = c;
  size_t i = first_row_after(c.seen_at);
  if (i == curve_.points.size()) return false;
  for (; i < curve_.points.size(); ++i)
    if (!evaluate(w, at(curve_.points[i].along, curve_.points[i].mu))) return false;
  if (!evaluate(w, p)) return false;
  c = w;
  return true;
}

size_t Tracer::first_row_after(double along) const {
  const double dir = o_.to > o_.from ? 1.0 : -1.0;
  size_t i = curve_.points.size();
  while (i > 0 && dir * (curve_.points[i - 1].along - along) > 1e-12) --i;
  return i;
}

bool Tracer::crossed_while_skipped(size_t j, const Competitor& last_seen) {
  const size_t i = first_row_after(last_seen.seen_at);
  if (i == curve_.points.size()) return false;  // no row skipped it
  // Rows i .. end skipped it: follow it along them to the first where it is unstable.
  Competitor w = last_seen;
  for (size_t r = i; r < curve_.points.size(); ++r) {
    const CurvePoint q = curve_.points[r];
    Competitor trial = w;
    if (!evaluate(trial, at(q.along, q.mu))) return false;  // the crossing is then taken where it was seen
    trial.seen_at = q.along;
    if (trial.value <= 0) {
      w = trial;
      continue;
    }
    if (r == 0) return false;
    // Back to the row before r (its snapshot: the last one holding r rows), j as it was there.
    size_t s = snapshots_.size();
    while (s > 0 && snapshots_[s - 1].rows > r) --s;
    if (s == 0 || snapshots_[s - 1].rows != r) return false;
    restore(s - 1);
    int k = -1;
    for (size_t m = 0; m < comps_.size(); ++m)
      if (comps_[m].kind == Kind::FiniteK && same_hump(comps_[m].mode.symmetry, comps_[m].mode.K, w.mode.symmetry, w.mode.K)) k = static_cast<int>(m);
    if (k < 0) {
      comps_.push_back(w);
      k = static_cast<int>(comps_.size()) - 1;
    }
    comps_[k] = w;
    at_last_row_ = comps_;
    comps_[k] = trial;
    crossing_ = k;
    cross_along_ = q.along;
    cross_z_ = Eigen::Vector3d(q.omega, q.K, q.mu);
    std::ostringstream m;
    m << "  the " << symmetry_code(w.mode.symmetry) << " competitor at K = " << w.mode.K << " turned unstable at "
      << along_name() << " = " << q.along << ", a row that did not evaluate it: back to " << along_name() << " = " << along_;
    say(m.str());
    return true;
  }
  at_last_row_[j] = w;  // the crossing lies after the last row: j as it was there
  return false;
}

bool Tracer::accept_row(double a, const Eigen::Vector3d& z) {
  const auto p = at(a, z(2));
  if (!curve_.points.empty() && (o_.to - o_.from) * (a - along_) < 0) {
    crossing_ = kFold;
    return true;
  }
  at_last_row_ = comps_;
  bool stop = false;
  double first_cross = HUGE_VAL;
  std::vector<size_t> lost;
  for (size_t j = 0; j < comps_.size(); ++j) {
    Competitor& c = comps_[j];
    if (std::isfinite(c.active_from) && (o_.to - o_.from) * (a - c.active_from) < 0) continue;
    if (!due(c, a)) continue;
    const Competitor seen = c;
    const double before = c.value;
    bool followed = evaluate(c, p) && !jumped(seen, c, a);
    if (!followed && c.kind == Kind::FiniteK) {
      c = seen;
      followed = follow_over_skipped_rows(c, p);
    }
    if (!followed) {
      // Lost (its maximum moved by half its K, merged, or was not followed across a long
      // step): kept stale, it would never warn again, and the next audit may be a chunk away
      // (figure 6 from nubar 0.23: the A hump near K = 2.4 lost at the first step, the S
      // branch traced on past the S -> A switch at 0.2451 and around its fold).
      c = seen;
      lost.push_back(j);
      continue;
    }
    if (std::isfinite(seen.seen_at) && std::abs(a - seen.seen_at) > 0) {
      // The larger of this rate and half the last: a growth that flattens for a step is not
      // taken as one that stopped moving.
      const double r = std::abs(c.value - seen.value) / std::abs(a - seen.seen_at);
      c.rate = std::isfinite(seen.rate) ? std::max(r, 0.5 * seen.rate) : r;
    }
    c.seen_at = a;
    if (c.value <= 0) continue;
    if (c.kind == Kind::FiniteK && crossed_while_skipped(j, seen)) return true;
    const double t = before < 0 ? before / (before - c.value) : 0.0;
    if (t < first_cross) first_cross = t, stop = true, crossing_ = static_cast<int>(j);
  }
  if (!stop && br_.long_wave()) {
    // a4 > 0 on the long-wave branch: Re Omega = a4 K^4 > 0 at a2 = 0, a finite-K hump has
    // left K = 0 and is unstable first.
    try {
      if (br_.lw.expand(cache_->class_pencil(p, Symmetry::Symmetric).pencil).a4 > 0) stop = true, crossing_ = kHumpLeavesZero;
    } catch (const std::exception&) {
      // the expansion at the accepted point was just computed; a failure here is caught there
    }
  }
  if (!stop && br_.kind == Kind::FiniteK && z(1) < o_.long_wave_K) {
    for (size_t j = 0; j < comps_.size(); ++j)
      if (comps_[j].kind == Kind::LongWave) stop = true, crossing_ = static_cast<int>(j);
  }
  if (stop) {
    cross_along_ = a;
    cross_z_ = z;
    return true;
  }
  br_.z = z;
  along_ = a;
  row(a, z);
  snapshot();
  if (lost.empty()) return false;
  // An audit at this row: its scan finds the lost humps where they are now. Not for a hump
  // whose growth, at its last rate, cannot reach zero before the next chunk end's audit finds
  // it anyway (on figure 6, five audits of 80 spectra for humps at growth -1.5 and below).
  bool audit_here = false;
  for (size_t j : lost) {
    const Competitor& c = comps_[j];
    const bool far = c.kind == Kind::FiniteK && std::isfinite(c.rate) && c.value < 0 &&
                     -c.value > 2 * c.rate * std::abs(next_chunk_end(a) - c.seen_at);
    audit_here = audit_here || !far;
  }
  for (size_t k = lost.size(); k-- > 0;) comps_.erase(comps_.begin() + static_cast<long>(lost[k]));
  if (!audit_here) return false;
  crossing_ = kAuditHere;
  return true;
}

double Tracer::next_chunk_end(double a) const {
  const double dir = o_.to > o_.from ? 1.0 : -1.0;
  return o_.from + dir * o_.chunk * (std::floor(dir * (a - o_.from) / o_.chunk + 1e-9) + 1);
}

// The long-wave branch a2(along, mu) = 0 by natural continuation in `along` on ln mu: a secant
// predictor, Newton on a2 at fixed `along` (neutral_point), the step halved where Newton fails
// or mu moves by more than half, grown where it is easy, and held so that the chord between
// consecutive rows stays within row_tolerance of the curve (relative in mu: |d2 ln mu| h^2 / 8).
// Not LOCA: with one unknown its arclength corrector, started from a predictor 2% off in mu at
// the source wall's (e_w = 1) steep start, wandered in `along` and never recovered; the long-wave
// curve has no fold in `along` in any case traced (it would be reported here, as a step that
// cannot be taken).
bool Tracer::trace_long_wave_to(double end) {
  crossing_ = -1;
  const double dir = end > along_ ? 1.0 : -1.0;
  double h = std::min(o_.max_step, std::abs(end - along_)) / 2;
  // d ln mu / d along over the last step; at the start the tangent -a2_along / a2_(ln mu): a
  // long-wave branch can leave a switch nearly vertically (e_w = 1, N = 64: width 51.7 at
  // nubar 0.305, 30.5 at 0.31), where a start at the old width is outside its Newton's reach.
  double a2_mu = NAN;
  double slope = long_wave_slope(along_, br_.z(2), &a2_mu);
  if (a2_mu < 0) {
    // a2 > 0 just below the row: long waves grow in narrower channels, so the row is no
    // boundary (e_w = 1, e_p = 0.93, N = 40: at the A -> long-wave crossing 0.304959 / 51.66,
    // the brute force finds S modes near K = 0.03 growing at nubar 0.31 from width 36 to 50;
    // a2 = 0 folds there, and the boundary drops to its lower root, about 30 at 0.31).
    std::ostringstream m;
    m << "tracing stopped: the long-wave branch at " << along_name() << " = " << along_ << " (" << mu_name() << " = "
      << br_.z(2) << ") has long waves growing below it (da2/d" << mu_name() << " = " << a2_mu
      << " < 0): the boundary jumps to a lower " << mu_name() << " there, which this tracer does not follow";
    curve_.message = m.str();
    return false;
  }
  std::string why;
  while (dir * (end - along_) > 1e-12) {
    const double step = std::min(h, std::abs(end - along_));
    const double an = std::abs(end - along_) - step <= 1e-12 ? end : along_ + dir * step;
    Eigen::Vector3d z = br_.z;
    if (std::isfinite(slope)) z(2) *= std::exp(slope * (an - along_));
    const LongWaveState saved = br_.lw;
    if (!neutral_point(br_, an, z, &why) || std::abs(std::log(z(2) / br_.z(2))) > std::log(1.5)) {
      br_.lw = saved;  // a wandering Newton must not choose the next branch
      h = 0.5 * step;
      if (h < 1e-7) {
        // A parameter out of its range there says more than Newton's failure.
        try {
          check_admissible(problem_, at(along_ + dir * 1e-6 * std::max(1.0, std::abs(along_)), br_.z(2)));
        } catch (const std::exception& ex) {
          why = ex.what();
        }
        std::ostringstream m;
        m << "tracing stopped: the long-wave branch (a2 = 0) has no neutral point within " << 2 * h << " beyond "
          << along_name() << " = " << along_ << " (" << mu_name() << " = " << br_.z(2) << ")" << (why.empty() ? "" : ": " + why);
        curve_.message = m.str();
        return false;
      }
      continue;
    }
    const double s_new = std::log(z(2) / br_.z(2)) / (an - along_);
    const double chord = std::isfinite(slope) ? std::abs(s_new - slope) * step / 8 : 0;
    slope = s_new;
    if (accept_row(an, z)) return false;
    h = std::min(o_.max_step, step * std::min(1.5, chord > 0 ? 0.9 * std::sqrt(o_.row_tolerance / chord) : 1.5));
  }
  return true;
}

double Tracer::long_wave_slope(double along, double mu, double* a2_mu) {
  try {
    LongWaveState s = br_.lw;
    LongWaveAdapter lw(*cache_, at(along, mu), plane_.along, plane_.mu, s);
    const Eigen::VectorXd x = lw.reduced(Eigen::Vector3d(0, 0, mu));
    Eigen::VectorXd da, dm;
    if (!lw.parameter_derivative(x, at(along, mu), plane_.along, da) || !lw.parameter_derivative(x, at(along, mu), plane_.mu, dm) || dm(0) == 0)
      return NAN;
    if (a2_mu) *a2_mu = dm(0);  // F = a2 / scale, scale > 0
    return -da(0) / (dm(0) * mu);
  } catch (const std::exception&) {
    return NAN;
  }
}

// Stable at (along_, mu), mu the top of the window: the competitors followed in `along` at this
// mu (max_step a step, a fresh scan every chunk and wherever a hump is lost) until one turns
// unstable. Then along_ is where it did (its growth's root by regula falsi, on the unstable
// side) with comps_ there, and the boundary enters the window there; false if none does up to
// `to` (curve_.complete, no rows, the note says so).
bool Tracer::march_at(double mu) {
  const double dir = o_.to > o_.from ? 1.0 : -1.0;
  double next_scan = along_ + dir * o_.chunk;
  double top = -HUGE_VAL;
  while (dir * (o_.to - along_) > 1e-12) {
    const double a = dir > 0 ? std::min(o_.to, along_ + o_.max_step) : std::max(o_.to, along_ - o_.max_step);
    const std::vector<Competitor> before = comps_;
    bool lost = false;
    for (auto& c : comps_) lost = !evaluate(c, at(a, mu)) || lost;
    const bool rescan = lost || dir * (a - next_scan) >= -1e-12;
    if (rescan) {
      comps_ = competitors(humps(at(a, mu)), at(a, mu));
      next_scan = a + dir * o_.chunk;
    }
    int j = -1;
    for (size_t i = 0; i < comps_.size(); ++i) {
      if (comps_[i].kind == Kind::FiniteK) top = std::max(top, comps_[i].value);
      if (comps_[i].value > 0 && (j < 0 || comps_[i].value > comps_[j].value)) j = static_cast<int>(i);
    }
    if (j < 0) {
      along_ = a;
      continue;
    }
    if (!rescan && before[j].value <= 0) {
      IllinoisBracket br{along_, a, before[j].value, comps_[j].value};  // lo stable, hi unstable
      Competitor c = before[j];
      for (int it = 0; it < 40 && std::abs(br.hi - br.lo) > 1e-7 * std::max(1.0, std::abs(br.hi)); ++it) {
        const double m = br.next();
        if (!evaluate(c, at(m, mu))) break;
        br.update(m, c.value);
      }
      const double entry = br.hi;
      for (auto& k : comps_) evaluate(k, at(entry, mu));
      along_ = entry;
    } else {
      along_ = a;
    }
    std::ostringstream m;
    m << "stable below " << mu_name() << " = " << mu << " for " << along_name() << " from " << o_.from << " to " << along_
      << ": the boundary enters there";
    curve_.note = m.str();
    say("  " + curve_.note);
    return true;
  }
  std::ostringstream m;
  m << "stable below " << mu_name() << " = " << mu << " for " << along_name() << " from " << o_.from << " to " << o_.to
    << " (largest growth of a finite-K hump there " << top << "): no boundary in the window";
  curve_.note = m.str();
  curve_.complete = true;
  say("  " + curve_.note);
  return false;
}

bool Tracer::trace_to(double end) {
  if (br_.long_wave()) return trace_long_wave_to(end);
  crossing_ = -1;
  NeutralAdapter neutral_adapter(*br_.ns, plane_.along);
  TracedAdapter& adapter = neutral_adapter;
  std::vector<double> pa = at(along_, br_.z(2));
  ArclengthOptions ao;
  ao.parameter = along_name();
  ao.start = along_;
  ao.stop = end;
  ao.initial_step = std::min(o_.max_step, std::abs(end - along_)) / 2;
  ao.max_step = o_.max_step;
  ao.min_step = 1e-7;
  // |F| <= 1e-11: F's column in mu is about 6e-4 (figure 6, nubar 0.05), so 1e-9 left a row's
  // width free by 6e-8 relative, and rows at one nubar moved by that with the step path.
  ao.tolerance = 1e-11;
  adapter.set_trust(along_, br_.z(2), 2 * o_.max_step);
  bool first = true, stop = false;
  ao.on_accept = [&](double a, const Eigen::VectorXd& x) {
    const Eigen::Vector3d z = adapter.full(x);
    adapter.set_trust(a, z(2), 2 * o_.max_step);
    if (first) {  // the start, already a row
      first = false;
      return;
    }
    if (!br_.long_wave()) {
      br_.ns->set_parameter(plane_.along, a);
      try {
        const NeutralEvaluation e = br_.ns->evaluate(z);
        br_.ns->set_borders(e.phi, e.psi);
      } catch (const std::exception&) {
        // the old borders still serve: they only need to keep the bordered matrix regular
      }
    }
    if (accept_row(a, z)) {
      stop = true;
      adapter.halt();
    }
  };
  const ArclengthResult r = continue_arclength(adapter, adapter.reduced(br_.z), pa, ao);
  if (stop) return false;
  if (!r.finished) {
    curve_.message = "tracing stopped: " + r.message;
    curve_.last_residual = r.last_residual;
    if (!adapter.last_refusal().empty()) curve_.message += "; the last evaluation refused: " + adapter.last_refusal();
    return false;
  }
  return true;
}

// The codimension-2 point between the traced branch (neutral at z0 at a0 with competitor j
// stable, at z1 at a1 with j unstable) and competitor j: Illinois regula falsi in `along` on
// gap = mu_traced - mu_j, each from its own bordered Newton.
bool Tracer::switch_between(double a0, const Eigen::Vector3d& z0, double a1, const Eigen::Vector3d& z1, int j, bool born) {
  Competitor c = comps_[j];
  Branch nb = promote(c, a1, Eigen::Vector3d(c.mode.omega.imag(), c.mode.K, z1(2)));
  const bool to_long = c.kind == Kind::LongWave;
  // A finite-K branch whose optimal K went to 0 joins the long-wave branch where it left:
  // solve the long-wave neutral point at the last accepted row.
  if (br_.kind == Kind::FiniteK && to_long && z1(1) < o_.long_wave_K) {
    Eigen::Vector3d zn(0, 0, z0(2));
    std::string why;
    if (!neutral_point(nb, a0, zn, &why)) {
      curve_.message = "switch to the long-wave branch at " + along_name() + " = " + std::to_string(a0) + ": " + why;
      return false;
    }
    nb.z = zn;
    cross_along_ = a0;
    cross_z_ = z0;
  } else {
    // v(a) = competitor j's growth at the traced branch's neutral point at a: negative at a0,
    // positive at a1, and zero exactly at the codimension-2 point (both neutral at one
    // (along, mu), each at its optimal K). Illinois regula falsi, each v from the traced
    // branch's bordered Newton (warm) and the competitor's followed maximum.
    // A hump born between the rows (audit: active from where it was found stable) has no
    // state at a0: the bracket starts where it does, on the chord.
    if (!born && std::isfinite(c.active_from) && (a1 - a0) * (c.active_from - a0) > 0 && (a1 - a0) * (a1 - c.active_from) > 0) {
      const double t = (c.active_from - a0) / (a1 - a0);
      return switch_between(c.active_from, z0 + t * (z1 - z0), a1, z1, j, true);
    }
    const std::string side_a0 = std::to_string(a0);
    double lo = a0, hi = a1, vlo = -1, vhi = c.value;
    // The competitor as it was at the row a0 (followed from there to a1 by accept_row): each
    // evaluation below starts from the state at the nearer end of the bracket, and from the
    // other if that fails (followed back from a1, a hump whose maximum moved fast was lost).
    Competitor c_lo = at_last_row_.size() == comps_.size() ? at_last_row_[j] : comps_[j], c_hi = comps_[j];
    {
      Competitor d = c_lo;
      Eigen::Vector3d zt = z0;
      std::string why;
      if (!neutral_point(br_, a0, zt, &why)) {
        curve_.message = "branch switch after " + along_name() + " = " + side_a0 + ": the traced branch: " + why;
        return false;
      }
      if (!evaluate(d, at(a0, zt(2)))) {
        std::ostringstream m;
        m << "branch switch after " << along_name() << " = " << side_a0 << ": the " << symmetry_code(d.mode.symmetry)
          << (d.kind == Kind::LongWave ? " long-wave" : "") << " competitor unstable at " << a1 << " (K = " << d.mode.K
          << ") is not followed back to " << side_a0 << " (its maximum moved or was lost)";
        curve_.message = m.str();
        return false;
      }
      vlo = d.value;
      c_lo = d;
    }
    if (!(vlo <= 0 && vhi > 0)) {
      std::ostringstream m;
      m << "branch switch between " << along_name() << " = " << a0 << " and " << a1 << ": the competitor's growth "
        << vlo << ", " << vhi << " does not change sign there";
      curve_.message = m.str();
      return false;
    }
    Eigen::Vector3d tl = z0, th = z1, ts = z1;
    double as = a1;
    std::string why;
    IllinoisBracket br{lo, hi, vlo, vhi};
    for (int it = 0; it < 80; ++it) {
      const double m = br.next();
      Eigen::Vector3d tm = tl + br.fraction(m) * (th - tl);
      const bool near_lo = br.fraction(m) < 0.5;
      Competitor d = near_lo ? c_lo : c_hi;
      if (!neutral_point(br_, m, tm, &why)) {
        curve_.message = "branch switch at " + along_name() + " = " + std::to_string(m) + ": the traced branch: " + why;
        return false;
      }
      if (!evaluate(d, at(m, tm(2))) && !(d = near_lo ? c_hi : c_lo, evaluate(d, at(m, tm(2))))) {
        curve_.message = "branch switch at " + along_name() + " = " + std::to_string(m) + ": the competitor is lost there";
        return false;
      }
      c = d;
      as = m, ts = tm;
      if (std::abs(d.value) <= 1e-12 || br.hi - br.lo <= 1e-14 * std::max(1.0, std::abs(m))) break;
      if (br.update(m, d.value)) th = tm, c_hi = d;
      else tl = tm, c_lo = d;
    }
    // The new branch's neutral point there: the competitor's (omega, K) at the traced mu,
    // polished by its own bordered Newton.
    Eigen::Vector3d zn(0, 0, ts(2));
    if (!nb.long_wave()) {
      nb.ns->set_borders(c.mode.right, c.mode.left);
      zn = Eigen::Vector3d(c.mode.omega.imag(), c.mode.K, ts(2));
    } else {
      nb.lw = c.lw;
    }
    if (!neutral_point(nb, as, zn, &why)) {
      curve_.message = "branch switch at " + along_name() + " = " + std::to_string(as) + ": the new branch: " + why;
      return false;
    }
    cross_along_ = as;
    cross_z_ = ts;
    nb.z = zn;
  }
  // Record: the old branch's last row at the switch, the switch, the new branch's first row.
  while (!curve_.points.empty() && curve_.points.back().branch == branch_id_ &&
         (o_.to - o_.from) * (curve_.points.back().along - cross_along_) > 0)
    curve_.points.pop_back();
  row(cross_along_, cross_z_);
  BranchSwitch sw;
  sw.along = cross_along_;
  sw.from_branch = branch_id_;
  sw.from_symmetry = br_.symmetry;
  sw.K_from = cross_z_(1);
  sw.long_wave_from = br_.long_wave();
  br_.z = cross_z_;
  Competitor old = demote(br_);
  comps_.erase(comps_.begin() + j);
  comps_.push_back(old);
  br_ = std::move(nb);
  ++branch_id_;
  sw.mu = br_.z(2);
  sw.to_branch = branch_id_;
  sw.to_symmetry = br_.symmetry;
  sw.K_to = br_.z(1);
  sw.long_wave_to = br_.long_wave();
  curve_.switches.push_back(sw);
  std::ostringstream m;
  m << "  branch switch at " << along_name() << " = " << sw.along << ": " << symmetry_code(sw.from_symmetry)
    << (sw.long_wave_from ? " long-wave" : "") << " K = " << sw.K_from << " -> " << symmetry_code(sw.to_symmetry)
    << (sw.long_wave_to ? " long-wave" : "") << " K = " << sw.K_to << ", " << mu_name() << " = " << sw.mu
    << " (not yet audited)";
  say(m.str());
  along_ = cross_along_;
  row(along_, br_.z);
  // Competitors at the new point.
  const auto p = at(along_, br_.z(2));
  for (auto& cc : comps_) evaluate(cc, p);
  return true;
}

// The long-wave branch's a4 changes sign between rows a0 (negative) and a1 (positive): the
// codimension-2 point a2 = a4 = 0, where a finite-K hump leaves K = 0, solved by regula falsi
// on a4 along the long-wave branch. The new branch (the symmetric hump) starts at a1, its
// maximum over K found from the mass mode's eigenvalue on a few small K and followed.
bool Tracer::hump_leaves_zero(double a0, const Eigen::Vector3d& z0, double a1, const Eigen::Vector3d& z1) {
  auto a4_at = [&](double a, Eigen::Vector3d& z, std::string& why) {
    if (!neutral_point(br_, a, z, &why)) return static_cast<double>(NAN);
    return br_.lw.expand(cache_->class_pencil(at(a, z(2)), Symmetry::Symmetric).pencil).a4;
  };
  std::string why;
  Eigen::Vector3d zl = z0, zh = z1;
  double lo = a0, hi = a1, flo = a4_at(a0, zl, why), fhi = a4_at(a1, zh, why);
  double as = a1;
  Eigen::Vector3d zs = zh;
  if (flo > 0 && fhi > 0) {
    // a4 > 0 already at the row the run started from (the start of a branch, or of a run
    // after an audit): the hump leaves from there.
    as = a0, zs = zl;
  } else if (!(flo <= 0 && fhi > 0)) {
    std::ostringstream m;
    m << "long-wave branch between " << along_name() << " = " << a0 << " and " << a1 << ": a4 does not change sign ("
      << flo << ", " << fhi << (why.empty() ? "" : "; " + why) << ")";
    curve_.message = m.str();
    return false;
  }
  IllinoisBracket br{lo, hi, flo, fhi};
  for (int it = 0; it < 60 && flo <= 0 && br.hi - br.lo > 1e-12; ++it) {
    const double m = br.next();
    Eigen::Vector3d zm = zl + br.fraction(m) * (zh - zl);
    const double fm = a4_at(m, zm, why);
    if (!std::isfinite(fm)) {
      curve_.message = "long-wave branch at " + along_name() + " = " + std::to_string(m) + ": " + why;
      return false;
    }
    as = m, zs = zm;
    if (std::abs(fm) < 1e-10) break;
    (br.update(m, fm) ? zh : zl) = zm;
  }
  // The hump at a1: the mass mode continued to a few small K (nearest the expansion's
  // eigenvalue), the largest growth followed to its maximum.
  Eigen::Vector3d z1n = z1;
  if (!neutral_point(br_, a1, z1n, &why)) {
    curve_.message = "long-wave branch at " + along_name() + " = " + std::to_string(a1) + ": " + why;
    return false;
  }
  const auto p1 = at(a1, z1n(2));
  const ClassPencil& cp = cache_->class_pencil(p1, Symmetry::Symmetric);
  const LongWaveExpansion e = br_.lw.expand(cp.pencil);
  FollowedMode best;
  double top = -HUGE_VAL;
  for (double K : {0.02, 0.05, 0.1, 0.2, 0.4}) {
    Eigenpair ep;
    if (!nearest_eigenpair(cp.pencil, K, long_wave_omega(e, K), ep)) continue;
    if (ep.omega.real() > top) {
      top = ep.omega.real();
      best.symmetry = Symmetry::Symmetric;
      best.K = K;
      best.omega = ep.omega;
      best.right = ep.right;
      best.left = ep.left;
    }
  }
  const FollowResult r = follow_to_maximum(cp.pencil, best, 1e-10, 40, 1e-4);
  curve_.competitor_solves += r.solves;
  if (!r.converged) {
    curve_.message = "the hump leaving K = 0 near " + along_name() + " = " + std::to_string(as) + ": " + r.message;
    return false;
  }
  Branch nb = promote(finite_competitor(best), a1, Eigen::Vector3d(best.omega.imag(), best.K, z1n(2)));
  Eigen::Vector3d zn = nb.z;
  if (!neutral_point(nb, a1, zn, &why)) {
    curve_.message = "the hump leaving K = 0 near " + along_name() + " = " + std::to_string(as) + ": " + why;
    return false;
  }
  nb.z = zn;
  row(as, zs);
  BranchSwitch sw;
  sw.along = as;
  sw.mu = zs(2);
  sw.from_branch = branch_id_;
  sw.from_symmetry = br_.symmetry;
  sw.K_from = 0;
  sw.long_wave_from = true;
  br_.z = zs;
  comps_.push_back(demote(br_));
  br_ = std::move(nb);
  ++branch_id_;
  sw.to_branch = branch_id_;
  sw.to_symmetry = br_.symmetry;
  sw.K_to = 0;  // the hump leaves K = 0 there; its K at the next row is the first row's
  sw.long_wave_to = false;
  curve_.switches.push_back(sw);
  std::ostringstream m;
  m << "  branch switch at " << along_name() << " = " << sw.along << ": S long-wave -> S finite K (a4 = 0, the hump leaves K = 0), "
    << mu_name() << " = " << sw.mu << " (not yet audited)";
  say(m.str());
  along_ = a1;
  row(along_, br_.z);
  const auto p = at(along_, br_.z(2));
  for (auto& cc : comps_) evaluate(cc, p);
  return true;
}

Tracer::Walk Tracer::walk_back(Competitor& c, const CurvePoint& a, const CurvePoint& b, double& where) {
  double t = 1, h = 1;  // c is known at the fraction t of the chord from a to b
  while (h >= 1.0 / 256) {
    const double s = std::max(0.0, t - h);
    Competitor e = c;
    if (!evaluate(e, at(a.along + s * (b.along - a.along), a.mu + s * (b.mu - a.mu)))) {
      h *= 0.5;
      continue;
    }
    c = e, t = s;
    if (c.value <= 0) {
      where = a.along + t * (b.along - a.along);
      return Walk::Stable;
    }
    if (t == 0) return Walk::Reached;
    h = std::min(1.0, 2 * h);
  }
  return Walk::Lost;
}

// A full scan at coarse N just on the stable side of the last row: humps nobody follows join
// the competitors. One already unstable means a switch was missed since an earlier audit: it
// is followed back over the rows to the last audit where it was stable, the trace is restored
// to that audit (rows, switches, branch, competitors) with the new competitor added, and
// traced again from there. Returns false (message set) if no audit had it stable.
bool Tracer::audit() {
  const PhaseClock clock(curve_.scan_cpu);
  const double audited = along_;
  const double mu = br_.z(2);
  const auto found = humps(at(along_, mu * (1.0 - o_.stable_side)));
  const auto p = at(along_, mu);
  for (const auto& f : found) {
    if (!br_.long_wave() && same_hump(br_.symmetry, br_.z(1), f.symmetry, f.K)) continue;  // the traced one
    int followed = -1;
    for (size_t j = 0; j < comps_.size(); ++j)
      if (comps_[j].kind == Kind::FiniteK && same_hump(comps_[j].mode.symmetry, comps_[j].mode.K, f.symmetry, f.K))
        followed = static_cast<int>(j);
    Competitor c = finite_competitor(f);
    if (!evaluate(c, p)) continue;
    if (followed >= 0) {
      // A competitor at this hump: its state refreshed from the scan. A follow lost at some row
      // keeps its old K and value (accept_row skips it), so matching K proves nothing; found
      // unstable here, it was missed (seen: e_p = 0.9, N = 48, an A hump at K = 4.5 with growth
      // 0.45 below the traced S width at nubar 0.257).
      c.active_from = comps_[followed].active_from;
      if (c.value <= 0) {
        comps_[followed] = c;
        continue;
      }
      comps_.erase(comps_.begin() + followed);
    } else if (c.value <= 0) {
      comps_.push_back(c);
      continue;
    }
    // Missed: follow it back row by row to the last row where it is stable (or where it was
    // born: a hump that does not exist further back), then restart from the latest audit
    // before that row with it added, active from that row on.
    Competitor back = c;
    bool stable_found = false;
    double from_along = NAN;
    size_t k = curve_.points.size() - 1;  // back is known at row k (the audited row)
    if (!evaluate(back, at(curve_.points[k].along, curve_.points[k].mu))) k = 0;
    // Row by row along the chords between them, steps halved where it is lost: a hump born
    // between two rows (one that does not exist at the earlier row) may be stable at first.
    while (k > 0) {
      const Walk w = walk_back(back, curve_.points[k - 1], curve_.points[k], from_along);
      if (w == Walk::Lost) break;
      --k;  // restart from a snapshot at or before row k
      if (w == Walk::Stable) {
        stable_found = true;
        break;
      }
    }
    bool restored = false;
    if (stable_found) {
      for (size_t s = snapshots_.size(); s-- > 0 && !restored;) {
        if (snapshots_[s].rows > k + 1) continue;
        restore(s);
        back.active_from = from_along;
        comps_.push_back(back);
        restored = true;
        restored_ = true;
        std::ostringstream m;
        m << "  audit at " << along_name() << " = " << audited << ": a " << symmetry_code(f.symmetry) << " mode at K = " << f.K
          << " unstable and unseen since " << along_name() << " = " << from_along << "; tracing again from " << along_name()
          << " = " << along_;
        say(m.str());
      }
    }
    if (restored && ++restores_ > 8) {
      curve_.message = "audit at " + along_name() + " = " + std::to_string(audited) + ": tracing again found the same missed mode";
      return false;
    }
    if (!restored) {
      curve_.message = "audit at " + along_name() + " = " + std::to_string(audited) + ": an unstable " +
                       std::string(1, symmetry_code(f.symmetry)) + " mode at K = " + std::to_string(f.K) +
                       (stable_found ? " that no row before it had stable" : " born unstable (the boundary jumps there)");
      return false;
    }
    return true;
  }
  snapshot();
  tell(TraceEvent::Audit);
  return true;
}

NeutralCurve Tracer::run() {
  const std::clock_t start = std::clock();
  trace();
  curve_.total_cpu = double(std::clock() - start) / CLOCKS_PER_SEC;
  return curve_;
}

void Tracer::trace() {
  try {
    first_point();
  } catch (const std::exception& e) {
    curve_.message = std::string("no starting point: ") + e.what();
    return;
  }
  if (curve_.points.empty()) return;  // stable in the whole window (curve_.note)
  const double dir = o_.to > o_.from ? 1.0 : -1.0;
  try {
    if (!audit()) return;
    // Audits on the grid from + k chunk, whatever restart happened: chunk ends are rows, and
    // the same rows (0.15, 0.25, ... in figure 6) whichever row a restart began from.
    auto next_on_grid = [&](double a) { return next_chunk_end(a); };
    double next_audit = next_on_grid(along_);
    while (dir * (o_.to - along_) > 1e-12) {
      // The next value of `at` beyond along_ (after a restore too): the trace lands there.
      double next_at = o_.to;
      for (double v : o_.at)
        if (dir * (v - along_) > 1e-12 && dir * (v - next_at) < 0) next_at = v;
      const double end = dir > 0 ? std::min({o_.to, next_audit, next_at}) : std::max({o_.to, next_audit, next_at});
      if (trace_to(end)) {
        along_ = end;
        if (dir * (next_audit - along_) <= 1e-12) {
          if (!audit()) return;
          next_audit = next_on_grid(along_);
        }
        continue;
      }
      if (crossing_ == kHumpLeavesZero) {
        if (!hump_leaves_zero(along_, br_.z, cross_along_, cross_z_)) return;
        continue;
      }
      if (crossing_ == kAuditHere || crossing_ == kFold) {
        const bool fold = crossing_ == kFold;
        restored_ = false;
        if (!audit()) return;
        if (fold && !restored_) {
          std::ostringstream m;
          m << "tracing stopped: the traced branch turns back in " << along_name() << " after " << along_name() << " = "
            << along_ << " (" << mu_name() << " = " << br_.z(2) << "), and the audit there finds no other mode unstable";
          curve_.message = m.str();
          return;
        }
        next_audit = next_on_grid(along_);
        continue;
      }
      if (crossing_ < 0) return;  // failed; message set
      if (!switch_between(along_, br_.z, cross_along_, cross_z_, crossing_)) return;
    }
  } catch (const std::exception& e) {
    std::ostringstream m;
    m << "tracing stopped after " << along_name() << " = " << along_ << ": " << e.what();
    curve_.message = m.str();
    return;
  }
  curve_.complete = true;
}

}  // namespace

NeutralCurve trace_neutral_curve(const PdeProblem& problem, const Grid& grid, std::vector<double> p,
                                 const TraceOptions& options) {
  Tracer t(problem, grid, std::move(p), options);
  return t.run();
}

}  // namespace nc
