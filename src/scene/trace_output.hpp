#pragma once
// The result files of a traced neutral curve, written as the trace goes (issue 9, item 8).
//
// CurveTables renders the rows of neutral_curve.csv and switches.csv. TraceRecorder holds the
// scene's files as they stand: the finished cases in full, and the case being traced as far as
// it got, its error and gradient cells empty until its estimates exist. It publishes them into
// the output directory (each file by one rename) at every audit that passes and at least every
// few seconds of accepted rows, keeps what a signal would leave (the same files, summary.json
// saying where and why it stopped), and, when a trace fails, publishes the traced part with its
// estimates and the reason. summary.json's `status` says which: running, complete, failed,
// stopped.
//
// RowProgress prints the progress lines: at an audit that passes, the rows it confirmed; in
// between, at most every two seconds, the last accepted row marked as not yet audited (a later
// audit may cut it, the tracer then says so).
#include <chrono>
#include <cmath>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "neutral/neutral/boundary_gradient.hpp"
#include "neutral/neutral/neutral_curve.hpp"
#include "neutral/neutral/neutral_errors.hpp"
#include "neutral/scene/scene.hpp"

namespace nc {

class CurveTables {
 public:
  // gparams: the gradient's parameters, `along` first (neutral_curve.csv writes it last).
  CurveTables(const SceneInput& in, const TraceOptions& o, std::vector<int> gparams);
  const std::string& curve_header() const { return curve_header_; }
  const std::string& switch_header() const { return switch_header_; }
  // The rows of one case; err and grads null: their cells empty (a trace not yet estimated).
  std::string curve_rows(const Case& c, const NeutralCurve& curve, const CurveErrors* err,
                         const std::vector<BoundaryGradient>* grads) const;
  std::string switch_rows(const Case& c, const NeutralCurve& curve, const CurveErrors* err,
                          const std::vector<BoundaryGradient>* grads) const;
  // The problem's derived columns (name, value) at (along, mu) of case c.
  std::vector<std::pair<std::string, double>> derived(const Case& c, double along, double mu) const;

 private:
  const SceneInput& in_;
  const TraceOptions& o_;
  const TracePlane plane_;
  std::vector<int> gparams_;
  std::string curve_header_, switch_header_;
};

class RowProgress {
 public:
  RowProgress(std::ostream& log, std::string along, std::string mu) : log_(log), along_(std::move(along)), mu_(std::move(mu)) {}
  void operator()(const NeutralCurve& curve, TraceEvent e);
  // The `along` of the last audit passed (NaN: none yet).
  double audited_to() const { return audited_to_; }
  void reset() { audited_to_ = NAN, confirmed_ = 0; }

 private:
  void line(const CurvePoint& p, const std::string& note);
  std::ostream& log_;
  std::string along_, mu_;
  double audited_to_ = NAN;
  size_t confirmed_ = 0;  // rows an audit has passed
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// An on_update that prints RowProgress's lines (a scene that writes its files at the end).
std::function<void(const NeutralCurve&, TraceEvent)> trace_progress(const TraceOptions& o,
                                                                     std::ostream& log);

class TraceRecorder {
 public:
  TraceRecorder(const SceneInput& in, const TraceOptions& o, const CurveTables& tables, const OutputDir& out,
                std::ostream& log);
  // The on_update of case c: the files kept current, published at audits and every few seconds.
  std::function<void(const NeutralCurve&, TraceEvent)> recorder(const Case& c);
  // A finished case: its rows and its summary entry (status complete added).
  void add_complete(const std::string& curve_rows, const std::string& switch_rows, nlohmann::json case_json);
  // Case c stopped (curve.message says why): its traced part, estimated if err and grads are
  // given, published with summary.json saying where and why (nothing, if nothing was traced
  // or published before).
  void publish_failure(const Case& c, const NeutralCurve& curve, const CurveErrors* err,
                       const std::vector<BoundaryGradient>* grads, const std::string& estimates_failed = "");
  // The run failed after something was published (an estimate, the plot): the last files
  // published again saying failed and why, unless publish_failure already did.
  void fail_published(const std::string& reason);
  std::string curve_csv() const { return tables_.curve_header() + done_curve_; }
  std::string switch_csv() const { return tables_.switch_header() + done_switches_; }
  // summary.json's cases so far, and its status fields for a finished run.
  nlohmann::json summary(const std::string& status) const;

 private:
  // The files with the current case's partial rows, and the summary saying `status`.
  void render(const Case& c, const NeutralCurve& curve, const CurveErrors* err, const std::vector<BoundaryGradient>* grads,
              const std::string& status, const std::string& reason, std::string& csv, std::string& sw,
              nlohmann::json& summary) const;
  void publish(const std::string& csv, const std::string& sw, const nlohmann::json& summary) const;
  const SceneInput& in_;
  const TraceOptions& o_;
  const CurveTables& tables_;
  const OutputDir& out_;
  RowProgress progress_;
  std::string done_curve_, done_switches_;
  nlohmann::json cases_ = nlohmann::json::array();
  std::chrono::steady_clock::time_point last_publish_ = std::chrono::steady_clock::now();
  struct Image {
    std::string csv, sw;
    nlohmann::json summary;
  };
  Image last_;  // the files as last rendered
  bool failed_ = false;
};

}  // namespace nc
