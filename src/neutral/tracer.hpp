// The tracer of trace_neutral_curve (neutral_curve.hpp): its branch, its competitors, its
// snapshots. Its methods live by job in tracer_*.cpp (start, competitors, switches, audits,
// the long-wave branch) and neutral_curve.cpp (the trace itself).
#pragma once

#include <cmath>
#include <ctime>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "neutral/neutral/neutral_curve.hpp"
#include "neutral/stability/mode_follower.hpp"
#include "traced_adapters.hpp"

namespace nc::tracing {

enum class Kind { FiniteK, LongWave };
constexpr int kHumpLeavesZero = -2;  // crossing_: a4 turned positive on the long-wave branch
// crossing_: a competitor was lost at the row just accepted; an audit there finds it again.
constexpr int kAuditHere = -3;
// crossing_: the traced branch turned back in `along` after the last row (a fold): the
// boundary cannot follow it, so another mode must be unstable there, which an audit finds.
constexpr int kFold = -4;
// |Re w1| above which a long-wave row's mass mode grows at first order in K (LongWaveState::re_w1).
constexpr double kFirstOrderGrowth = 1e-6;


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

inline Competitor finite_competitor(const FollowedMode& f) {
  Competitor c;
  c.mode = f;
  c.value = f.growth();
  return c;
}

inline bool same_hump(Symmetry a, double Ka, Symmetry b, double Kb) {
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
  bool first_order_stretch_ = false;  // the last row was long-wave with Re w1 beyond round-off
  std::pair<std::vector<double>, std::vector<FollowedMode>> last_scan_;  // humps(p): its p and humps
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

}  // namespace nc::tracing
