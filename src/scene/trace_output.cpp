#include "trace_output.hpp"

#include <csignal>
#include <cmath>
#include <memory>
#include <ostream>
#include <sstream>

#include "kinds.hpp"

namespace nc {

namespace {
std::string dname(const std::string& of, const std::string& p) { return "d" + of + "_d" + p; }

std::string signal_name(int sig) {
  return sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT" : sig == SIGHUP ? "SIGHUP" : "signal " + std::to_string(sig);
}
}  // namespace

CurveTables::CurveTables(const SceneInput& in, const TraceOptions& o, std::vector<int> gparams)
    : in_(in), o_(o), plane_(trace_plane(*in.problem, o)), gparams_(std::move(gparams)) {
  const auto params = in.problem->parameters();
  const std::string a = o.along, m = o.solve_for;
  std::ostringstream csv, sw;
  for (const auto& v : in.varying_names) csv << v << ",", sw << v << ",";
  csv << a << "," << m;
  sw << a << "," << m;
  for (const auto& d : derived(in.cases.front(), o.from, 1.0)) csv << "," << d.first, sw << "," << d.first;
  // The wavenumber and the speed under the problem's names (granular flow: K, speed).
  const std::string kn = presentation_of(*in.problem).wavenumber;
  csv << "," << kn << ",frequency," << presentation_of(*in.problem).speed << ",symmetry,branch,onset,error," << kn << "_error";
  for (size_t j = 1; j < gparams_.size(); ++j) csv << "," << dname(m, params[gparams_[j]].name);
  csv << "," << dname(m, a) << "\n";
  sw << ",from_branch,to_branch,from_symmetry,to_symmetry," << kn << "_from," << kn << "_to,error,along_error";
  for (size_t j = 1; j < gparams_.size(); ++j)
    sw << "," << dname(a, params[gparams_[j]].name) << "," << dname(m, params[gparams_[j]].name);
  sw << "\n";
  curve_header_ = csv.str();
  switch_header_ = sw.str();
}

std::vector<std::pair<std::string, double>> CurveTables::derived(const Case& c, double along, double mu) const {
  std::vector<double> p = c.p;
  p[plane_.along] = along;
  p[plane_.mu] = mu;
  return derived_values(*in_.problem, p.data());
}

std::string CurveTables::curve_rows(const Case& c, const NeutralCurve& curve, const CurveErrors* err,
                                    const std::vector<BoundaryGradient>* grads) const {
  std::ostringstream csv;
  for (size_t i = 0; i < curve.points.size(); ++i) {
    const CurvePoint& pt = curve.points[i];
    for (const auto& v : c.varying) csv << num(v.second) << ",";
    csv << num(pt.along) << "," << num(pt.mu);
    for (const auto& d : derived(c, pt.along, pt.mu)) csv << "," << num(d.second);
    csv << "," << num(pt.K) << "," << num(pt.omega) << "," << num(pt.speed) << "," << symmetry_code(pt.symmetry) << ","
        << pt.branch << "," << (pt.long_wave ? "long-wave" : "finite-K") << ",";
    if (err) csv << num(err->rows[i]) << "," << num(err->rows_K[i]);
    else csv << ",";
    for (size_t j = 1; j < gparams_.size(); ++j) csv << "," << (grads ? num((*grads)[i].dmu_dp[j]) : "");
    csv << "," << (grads ? num((*grads)[i].dmu_dp[0]) : "") << "\n";
  }
  return csv.str();
}

std::string CurveTables::switch_rows(const Case& c, const NeutralCurve& curve, const CurveErrors* err,
                                     const std::vector<BoundaryGradient>* grads) const {
  // A switch's movement from the rows of both branches at it (the tracer writes the row of
  // each branch at a crossing of two branches). Where it does not (a long-wave onset turning
  // into a finite-K one where a4 = 0, e.g. the source wall at nubar 0.109: the two branches
  // meet tangentially there and the crossing formula does not apply) the cells stay empty.
  auto row_at = [&](const BranchSwitch& s, int branch) -> const BoundaryGradient* {
    if (!grads) return nullptr;
    for (size_t i = 0; i < curve.points.size(); ++i)
      if (curve.points[i].branch == branch && std::abs(curve.points[i].along - s.along) <= 1e-12 * std::abs(s.along))
        return &(*grads)[i];
    return nullptr;
  };
  std::ostringstream sw;
  for (size_t k = 0; k < curve.switches.size(); ++k) {
    const BranchSwitch& s = curve.switches[k];
    const BoundaryGradient* gf = row_at(s, s.from_branch);
    const BoundaryGradient* gt = row_at(s, s.to_branch);
    SwitchGradient sg;
    if (gf && gt) sg = switch_gradient(*gf, *gt);
    for (const auto& v : c.varying) sw << num(v.second) << ",";
    sw << num(s.along) << "," << num(s.mu);
    for (const auto& d : derived(c, s.along, s.mu)) sw << "," << num(d.second);
    sw << "," << s.from_branch << "," << s.to_branch << "," << symmetry_code(s.from_symmetry) << ","
       << symmetry_code(s.to_symmetry) << "," << num(s.K_from) << "," << num(s.K_to) << ",";
    if (err) sw << num(err->switches[k]) << "," << num(err->switches_along[k]);
    else sw << ",";
    for (size_t j = 1; j < gparams_.size(); ++j)
      if (sg.dalong_dp.empty()) sw << ",,";
      else sw << "," << num(sg.dalong_dp[j - 1]) << "," << num(sg.dmu_dp[j - 1]);
    sw << "\n";
  }
  return sw.str();
}

void RowProgress::line(const CurvePoint& p, const std::string& note) {
  std::ostringstream m;
  m << "  " << along_ << " = " << p.along << ": " << mu_ << " = " << p.mu << ", K = " << p.K << ", "
    << symmetry_code(p.symmetry) << (p.long_wave ? " long-wave" : "") << note;
  log_ << m.str() << std::endl;
  last_ = std::chrono::steady_clock::now();
}

void RowProgress::operator()(const NeutralCurve& curve, TraceEvent e) {
  if (curve.points.empty()) return;
  const CurvePoint& last = curve.points.back();
  if (e == TraceEvent::Discard) {
    // Cut back to an audit that passed: the rows left are the audited ones.
    confirmed_ = curve.points.size();
    audited_to_ = last.along;
    return;
  }
  if (e == TraceEvent::Audit) {
    const size_t fresh = curve.points.size() - std::min(confirmed_, curve.points.size());
    confirmed_ = curve.points.size();
    audited_to_ = last.along;
    std::ostringstream m;
    m << ": audited (" << curve.points.size() << " rows, " << curve.switches.size() << " switches so far, " << fresh
      << " since the last audit)";
    line(last, m.str());
    return;
  }
  if (std::chrono::steady_clock::now() - last_ > std::chrono::seconds(2)) line(last, " (accepted, not yet audited)");
}

std::function<void(const NeutralCurve&, TraceEvent)> trace_progress(const TraceOptions& o,
                                                                     std::ostream& log) {
  auto p = std::make_shared<RowProgress>(log, o.along, o.solve_for);
  return [p](const NeutralCurve& curve, TraceEvent e) { (*p)(curve, e); };
}

TraceRecorder::TraceRecorder(const SceneInput& in, const TraceOptions& o, const CurveTables& tables, const OutputDir& out,
                             std::ostream& log)
    : in_(in),
      o_(o),
      tables_(tables),
      out_(out),
      progress_(log, o.along, o.solve_for) {}

void TraceRecorder::add_complete(const std::string& curve_rows, const std::string& switch_rows, nlohmann::json case_json) {
  done_curve_ += curve_rows;
  done_switches_ += switch_rows;
  case_json["status"] = "complete";
  cases_.push_back(std::move(case_json));
}

nlohmann::json TraceRecorder::summary(const std::string& status) const {
  nlohmann::json s;
  s["status"] = status;
  s["cases"] = cases_;
  return s;
}

void TraceRecorder::render(const Case& c, const NeutralCurve& curve, const CurveErrors* err,
                           const std::vector<BoundaryGradient>* grads, const std::string& status, const std::string& reason,
                           std::string& csv, std::string& sw, nlohmann::json& summary) const {
  const std::string a = o_.along, m = o_.solve_for;
  csv = curve_csv() + tables_.curve_rows(c, curve, err, grads);
  sw = switch_csv() + tables_.switch_rows(c, curve, err, grads);
  summary = this->summary(status);
  nlohmann::json j;
  for (const auto& v : c.varying) j[v.first] = v.second;
  j["status"] = status;
  j["points"] = curve.points.size();
  j["switches"] = curve.switches.size();
  j["estimated"] = err != nullptr;  // error and gradient cells filled
  if (!curve.note.empty()) j["note"] = curve.note;
  if (!curve.warnings.empty()) j["warnings"] = curve.warnings;
  summary["cases"].push_back(j);
  if (!c.varying.empty()) summary["case"] = c.label();
  if (curve.points.empty()) {
    summary["last_row"] = nullptr;
  } else {
    const CurvePoint& p = curve.points.back();
    summary["last_row"] = {{a, p.along}, {m, p.mu}, {presentation_of(*in_.problem).wavenumber, p.K}, {"symmetry", std::string(1, symmetry_code(p.symmetry))},
                           {"onset", p.long_wave ? "long-wave" : "finite-K"}};
  }
  if (std::isfinite(progress_.audited_to())) summary["audited_to"] = progress_.audited_to();
  if (!reason.empty()) summary["reason"] = reason;
  if (std::isfinite(curve.last_residual)) summary["last_residual"] = curve.last_residual;
}

void TraceRecorder::publish(const std::string& csv, const std::string& sw, const nlohmann::json& summary) const {
  // summary.json last: once it says where the trace is, the tables it describes are there.
  out_.publish("neutral_curve.csv", csv);
  out_.publish("switches.csv", sw);
  out_.publish_json("summary.json", summary);
}

std::function<void(const NeutralCurve&, TraceEvent)> TraceRecorder::recorder(const Case& c) {
  progress_.reset();
  return [this, &c](const NeutralCurve& curve, TraceEvent e) {
    progress_(curve, e);
    std::string csv, sw;
    nlohmann::json s;
    render(c, curve, nullptr, nullptr, "running", "", csv, sw, s);
    // What a signal leaves: the rows accepted so far, the summary saying it stopped. Set
    // before publishing, so that a signal never leaves older rows than were published.
    nlohmann::json stopped = s;
    stopped["status"] = "stopped";
    stopped["cases"].back()["status"] = "stopped";
    out_.on_signal([csv, sw, stopped](int sig) mutable {
      stopped["reason"] = "stopped by " + signal_name(sig);
      return std::vector<std::pair<std::string, std::string>>{
          {"neutral_curve.csv", csv}, {"switches.csv", sw}, {"summary.json", stopped.dump(2) + "\n"}};
    });
    last_ = {csv, sw, s};
    const auto now = std::chrono::steady_clock::now();
    if (e != TraceEvent::Row || !out_.published() || now - last_publish_ > std::chrono::seconds(3)) {
      publish(csv, sw, s);
      last_publish_ = now;
    }
  };
}

void TraceRecorder::publish_failure(const Case& c, const NeutralCurve& curve, const CurveErrors* err,
                                    const std::vector<BoundaryGradient>* grads, const std::string& estimates_failed) {
  // Nothing traced and nothing published: the directory stays as it was, as for any failure.
  if (curve.points.empty() && cases_.empty() && !out_.published()) return;
  std::string csv, sw;
  nlohmann::json s;
  render(c, curve, err, grads, "failed", curve.message, csv, sw, s);
  if (!estimates_failed.empty()) s["cases"].back()["estimates_failed"] = estimates_failed;
  last_ = {csv, sw, s};
  failed_ = true;
  publish(csv, sw, s);
}

void TraceRecorder::fail_published(const std::string& reason) {
  if (failed_ || !out_.published()) return;
  Image f = last_;
  f.summary["status"] = "failed";
  f.summary["cases"].back()["status"] = "failed";
  f.summary["reason"] = reason;
  publish(f.csv, f.sw, f.summary);
  failed_ = true;
}

}  // namespace nc
