#pragma once
// The stability boundary traced directly: the neutral point of the dominant branch followed
// in one parameter (`along`, e.g. nubar) by LOCA's pseudo-arclength Stepper on the bordered
// system (omega, K, mu), mu the other parameter (e.g. the width), no contour map on the way.
//
// Competitors, not spectra. One scan at the start (dense spectra over a K grid at a coarse
// resolution) finds every hump of Re Omega(K) per symmetry class; each becomes a competitor,
// followed at every accepted point of the trace by its own small Newton (ModeFollower: its
// eigenvalue from its warm eigenvectors, its K maximised), a few LU factorisations of the
// pencil the traced point already has. The long-wave mass mode is a competitor too. When a
// competitor's growth turns positive at a traced point, it is unstable first there: the switch
// is solved, not bisected, as the point where both branches are neutral at the same (along,
// mu), each at its own optimal K (a secant in `along` on the difference of their neutral mu,
// each from its own bordered Newton), recorded, and the trace goes on along the new branch;
// the old branch becomes a competitor.
//
// Full spectra are an audit only, at a few points (every audit_every in `along`) at coarse N:
// a hump no competitor follows joins them, and if it is already unstable, the stretch back to
// the previous audit is re-checked with it and the switch solved where it crossed.
//
// The long-wave mass mode, Omega = -i c1 K + a2 K^2 + ... (its regular expansion in K,
// long_wave.hpp), is a competitor whose value is a2 itself; a long-wave branch solves a2 = 0
// exactly (unknown mu), and its rows carry K = 0, speed c1 and onset long-wave. A finite-K
// branch whose optimal K falls below long_wave_K joins the long-wave branch there.
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "neutral/neutral/neutral_system.hpp"

namespace nc {

struct CurvePoint {
  double along = 0, mu = 0, K = 0, omega = 0;
  Symmetry symmetry = Symmetry::Symmetric;
  int branch = 0;
  bool long_wave = false;  // K = 0, omega = 0: the row solves a2 = 0 exactly
  double speed = 0;        // -omega / K; the kinematic wave speed c1 on a long-wave row
};

struct BranchSwitch {
  double along = 0, mu = 0;
  int from_branch = 0, to_branch = 0;
  Symmetry from_symmetry = Symmetry::Symmetric, to_symmetry = Symmetry::Symmetric;
  double K_from = 0, K_to = 0;
  bool long_wave_from = false, long_wave_to = false;
};

struct NeutralCurve;

// What the tracer tells on_update about the curve it has so far. Row: a row was appended
// (accepted; a later audit may still discard it). Audit: an audit passed, so the rows so far
// were checked against full spectra. Discard: an audit found a mode that was missed and cut
// the rows and switches back to an earlier audit, from which it traces again.
enum class TraceEvent { Row, Audit, Discard };

struct TraceOptions {
  // The plane by parameter name (lenses, as the scene's neutral.along and neutral.solve_for):
  // traced along `along`, solved for `solve_for`; the tracer resolves them once (trace_plane).
  std::string along, solve_for;
  double from = 0, to = 0;          // range of `along`
  double mu_min = 5, mu_max = 60;   // where to look for the first boundary point
  double chunk = 0.05;              // audits every `chunk` in `along`
  double max_step = 0.02;           // largest arclength step
  double row_tolerance = 1e-4;      // long-wave rows: chord between rows within this of the curve (relative)
  std::vector<double> K_grid;       // for the start scan and the audits
  double long_wave_K = 0.02;        // optimal K below this: long-wave onset
  double stable_side = 1e-3;        // audits look at mu (1 - stable_side)
  int audit_N = 0;                  // resolution of scan and audits (0: 3/4 of the grid's N, at least 24)
  std::vector<double> at;           // values of `along` at which the trace lands exactly (a row each)
  std::function<void(const std::string&)> progress;  // switches, audits that trace again, notes
  // The curve as it stands, after each event (rows and switches written as the trace goes).
  std::function<void(const NeutralCurve&, TraceEvent)> on_update;
};

struct NeutralCurve {
  std::vector<CurvePoint> points;
  std::vector<BranchSwitch> switches;
  bool complete = false;
  std::string message;
  std::string note;                 // where the boundary is outside the window (stable below mu_max)
  // Rows the trace kept that are not the neutral points they look like (one line per stretch):
  // long-wave rows where the discrete mass mode grows at first order in K (Tracer::row).
  std::vector<std::string> warnings;
  double last_residual = NAN;       // of the last solve that failed since the last row (NaN: none)
  int safety_checks = 0;            // full-spectrum scans and audits
  int competitor_solves = 0;        // LU factorisations spent following competitors
  // Process CPU seconds per phase (both cores counted): dense scans and audits, following the
  // competitors at the rows, and the whole trace (the rest is the traced branch's own solves).
  double scan_cpu = 0, competitor_cpu = 0, total_cpu = 0;
};

// The parameter indices of the options' plane in `problem`, resolved once by name: the hot
// loops index the parameter vector. Throws std::invalid_argument naming a parameter the
// problem lacks, or the same parameter twice.
struct TracePlane {
  int along = 0, mu = 0;
};
TracePlane trace_plane(const PdeProblem& problem, const TraceOptions& options);

NeutralCurve trace_neutral_curve(const PdeProblem& problem, const Grid& grid, std::vector<double> p,
                                 const TraceOptions& options);

}  // namespace nc
