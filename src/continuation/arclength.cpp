#include "neutral/continuation/arclength.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <LOCA.H>
#include <LOCA_LAPACK.H>
#include <LOCA_StatusTest_Abstract.H>

namespace nc {
namespace {

// LOCA's view of a ParametrizedSystem: parameters travel by name in a LOCA::ParameterVector.
class LocaInterface : public LOCA::LAPACK::Interface {
 public:
  LocaInterface(const ParametrizedSystem& system, const Eigen::VectorXd& x0, const std::vector<double>& p,
                ArclengthResult& result, const ArclengthOptions& o)
      : system_(system), names_(system.parameter_names()), p_(p), x0_(static_cast<int>(x0.size())), result_(result),
        on_accept_(o.on_accept), stop_when_(o.stop_when) {
    for (int i = 0; i < x0.size(); ++i) x0_(i) = x0(i);
    for (size_t k = 0; k < names_.size(); ++k) params_.addParameter(names_[k], p_[k]);
  }
  const NOX::LAPACK::Vector& getInitialGuess() override { return x0_; }
  bool computeF(NOX::LAPACK::Vector& f, const NOX::LAPACK::Vector& x) override {
    Eigen::VectorXd fx;
    const bool ok = system_.residual(to_eigen(x), p_, fx);
    // Outside the domain (a predictor step beyond nu_m, say) F is reported as huge rather than
    // as an error: Newton then fails and LOCA cuts the step, instead of aborting the run.
    // Every entry is written: a refusal may leave fx empty, and a stale f from the last
    // evaluation would then pass for a converged one (LOCA once accepted widths down to -107
    // this way, every one of them refused by the residual).
    const bool usable = ok && fx.size() == f.length();
    for (int i = 0; i < f.length(); ++i) f(i) = usable ? fx(i) : 1e30;
    result_.last_residual = usable ? fx.norm() : HUGE_VAL;
    return true;
  }
  bool computeJacobian(NOX::LAPACK::Matrix<double>& J, const NOX::LAPACK::Vector& x) override {
    Eigen::MatrixXd Jx;
    const bool ok = system_.jacobian(to_eigen(x), p_, Jx);
    const bool usable = ok && Jx.rows() == J.numRows() && Jx.cols() == J.numCols();
    for (int i = 0; i < J.numRows(); ++i)
      for (int j = 0; j < J.numCols(); ++j) J(i, j) = usable ? Jx(i, j) : (i == j ? 1.0 : 0.0);
    return true;
  }
  void setParams(const LOCA::ParameterVector& pv) override {
    for (size_t k = 0; k < names_.size(); ++k) p_[k] = pv.getValue(names_[k]);
  }
  void printSolution(const NOX::LAPACK::Vector& x, const double value) override {
    // LOCA may step past a bound before landing on it exactly: such a step is not returned;
    // nor any after stop_when (the Stepper's closing attempt to reach a bound).
    if (stop_requested_) return;
    if (value > hi_ + 1e-12 * std::max(1.0, std::abs(hi_)) || value < lo_ - 1e-12 * std::max(1.0, std::abs(lo_))) return;
    result_.points.push_back({value, to_eigen(x)});
    if (on_accept_) on_accept_(value, result_.points.back().x);
    if (stop_when_ && stop_when_(value, result_.points.back().x)) stop_requested_ = true;
  }
  const LOCA::ParameterVector& params() const { return params_; }
  // dF/dp for parameter id k (ids are the parameters' indices) at x, if the system has it.
  bool parameter_derivative(const NOX::LAPACK::Vector& x, int k, NOX::LAPACK::Vector& out) {
    Eigen::VectorXd d;
    if (!system_.parameter_derivative(to_eigen(x), p_, k, d) || d.size() != out.length() || !d.allFinite()) return false;
    for (int i = 0; i < out.length(); ++i) out(i) = d(i);
    return true;
  }
  void set_bounds(double lo, double hi) {
    lo_ = lo;
    hi_ = hi;
  }
  bool stop_requested() const { return stop_requested_; }
  // The run is over: stop_when said so, the last accepted step landed on a bound, or the
  // step budget is spent.
  bool done(int max_steps) const {
    if (stop_requested_) return true;
    const auto& pts = result_.points;
    if (pts.size() < 2) return false;
    const double v = pts.back().value;
    auto at = [&](double b) { return std::abs(v - b) <= 1e-9 * std::max(1.0, std::abs(b)); };
    return at(lo_) || at(hi_) || static_cast<int>(pts.size()) - 1 >= max_steps;
  }

 private:
  static Eigen::VectorXd to_eigen(const NOX::LAPACK::Vector& v) {
    Eigen::VectorXd e(v.length());
    for (int i = 0; i < v.length(); ++i) e(i) = v(i);
    return e;
  }
  const ParametrizedSystem& system_;
  std::vector<std::string> names_;
  std::vector<double> p_;
  LOCA::ParameterVector params_;
  NOX::LAPACK::Vector x0_;
  ArclengthResult& result_;
  std::function<void(double, const Eigen::VectorXd&)> on_accept_;
  std::function<bool(double, const Eigen::VectorXd&)> stop_when_;
  double lo_ = 0, hi_ = 0;
  bool stop_requested_ = false;
};

// LOCA's dense group, taking dF/dp from the system where it has it (one tangent solve instead
// of a second residual evaluation, which for a bordered system is a base-state re-solve).
class Group : public LOCA::LAPACK::Group {
 public:
  Group(const Teuchos::RCP<LOCA::GlobalData>& gd, LocaInterface& i) : LOCA::LAPACK::Group(gd, i), iface_(i) {}
  Group(const Group& source, NOX::CopyType type) : LOCA::LAPACK::Group(source, type), iface_(source.iface_) {}
  Teuchos::RCP<NOX::Abstract::Group> clone(NOX::CopyType type = NOX::DeepCopy) const override {
    return Teuchos::rcp(new Group(*this, type));
  }
  NOX::Abstract::Group::ReturnType computeDfDpMulti(const std::vector<int>& ids, NOX::Abstract::MultiVector& dfdp,
                                                    bool isValidF) override {
    if (!isValidF) {
      const auto status = computeF();
      if (status != NOX::Abstract::Group::Ok) return status;
      dfdp[0] = getF();
    }
    iface_.setParams(getParams());
    const auto& x = dynamic_cast<const NOX::LAPACK::Vector&>(getX());
    for (size_t i = 0; i < ids.size(); ++i) {
      auto& col = dynamic_cast<NOX::LAPACK::Vector&>(dfdp[static_cast<int>(i) + 1]);
      if (!iface_.parameter_derivative(x, ids[i], col)) return LOCA::LAPACK::Group::computeDfDpMulti(ids, dfdp, true);
    }
    return NOX::Abstract::Group::Ok;
  }

 private:
  LocaInterface& iface_;
};

// The Stepper's end test. Given one, LOCA's Stepper consults it instead of its own bound and
// step-count checks, so it repeats them: a bound reached, max_steps taken, or stop_when.
class EndOfRun : public LOCA::StatusTest::Abstract {
 public:
  EndOfRun(const LocaInterface& iface, int max_steps) : iface_(iface), max_steps_(max_steps) {}
  LOCA::StatusTest::StatusType checkStatus(const LOCA::Abstract::Iterator&, LOCA::StatusTest::CheckType) override {
    status_ = iface_.done(max_steps_) ? LOCA::StatusTest::Finished : LOCA::StatusTest::NotFinished;
    return status_;
  }
  LOCA::StatusTest::StatusType getStatus() const override { return status_; }
  std::ostream& print(std::ostream& s, int) const override { return s << "stop_when\n"; }

 private:
  const LocaInterface& iface_;
  int max_steps_;
  LOCA::StatusTest::StatusType status_ = LOCA::StatusTest::Unevaluated;
};

}  // namespace

ArclengthResult continue_arclength(const ParametrizedSystem& system, const Eigen::VectorXd& x0,
                                   const std::vector<double>& p, const ArclengthOptions& o) {
  ArclengthResult result;
  const auto names = system.parameter_names();
  bool known = false;
  for (const auto& n : names) known = known || n == o.parameter;
  if (!known) throw std::invalid_argument("no parameter named " + o.parameter);
  const double dir = o.stop >= o.start ? 1.0 : -1.0;
  const bool wide = std::isfinite(o.lower) || std::isfinite(o.upper);
  const double lo = std::isfinite(o.lower) ? o.lower : std::min(o.start, o.stop);
  const double hi = std::isfinite(o.upper) ? o.upper : std::max(o.start, o.stop);
  if (lo > std::min(o.start, o.stop) || hi < std::max(o.start, o.stop))
    throw std::invalid_argument("continuation bounds must contain start and stop");

  auto pl = Teuchos::rcp(new Teuchos::ParameterList);
  auto& loca = pl->sublist("LOCA");
  auto& st = loca.sublist("Stepper");
  st.set("Continuation Method", "Arc Length");
  st.set("Continuation Parameter", o.parameter);
  st.set("Initial Value", o.start);
  st.set("Max Value", hi);
  st.set("Min Value", lo);
  st.set("Max Steps", o.max_steps);
  st.set("Max Nonlinear Iterations", 12);
  st.set("Hit Continuation Bound", true);
  if (!o.scale_arclength) loca.sublist("Stepper").set("Enable Arc Length Scaling", false);
  // The secant predictor's first step is LOCA's constant predictor by default: the corrector
  // then starts at the old point, and on the neutral system (from nubar 0.05, figure 6) its
  // first Newton iterate left the branch (K -0.16 for 0.80). The tangent costs one dF/dp.
  loca.sublist("Predictor").set("Method", "Secant");
  loca.sublist("Predictor").sublist("First Step Predictor").set("Method", "Tangent");
  auto& ss = loca.sublist("Step Size");
  ss.set("Initial Step Size", dir * o.initial_step);
  ss.set("Max Step Size", o.max_step);
  ss.set("Min Step Size", o.min_step);
  ss.set("Aggressiveness", 0.5);
  loca.sublist("Utilities").set("Output Information", 0);
  // The Stepper prints its status test's result at the end whatever the level: to nowhere.
  thread_local std::ostream null_stream(nullptr);  // one per thread: cases trace concurrently
  loca.sublist("Utilities").set("Output Stream", Teuchos::rcp(&null_stream, false));
  loca.sublist("Utilities").set("Error Stream", Teuchos::rcp(&null_stream, false));
  auto& nl = pl->sublist("NOX");
  nl.sublist("Printing").set("Output Information", 0);
  nl.sublist("Printing").set("Output Stream", Teuchos::rcp(&null_stream, false));
  nl.sublist("Printing").set("Error Stream", Teuchos::rcp(&null_stream, false));
  nl.set("Nonlinear Solver", "Line Search Based");

  auto gd = LOCA::createGlobalData(pl);
  auto iface = Teuchos::rcp(new LocaInterface(system, x0, p, result, o));
  iface->set_bounds(lo, hi);
  auto grp = Teuchos::rcp(new Group(gd, *iface));
  grp->setParams(iface->params());
  // Converged: F at the tolerance, or F small and the Newton update at round-off (wide channels
  // have residual rows of size width^2, whose round-off floor lies above a fixed tolerance).
  auto normf = Teuchos::rcp(new NOX::StatusTest::NormF(o.tolerance));
  auto normf_loose = Teuchos::rcp(new NOX::StatusTest::NormF(1e4 * o.tolerance));
  auto update = Teuchos::rcp(new NOX::StatusTest::NormUpdate(1e-10));
  auto roundoff = Teuchos::rcp(new NOX::StatusTest::Combo(NOX::StatusTest::Combo::AND, normf_loose, update));
  auto maxit = Teuchos::rcp(new NOX::StatusTest::MaxIters(12));
  auto combo = Teuchos::rcp(new NOX::StatusTest::Combo(NOX::StatusTest::Combo::OR, normf, roundoff));
  combo->addStatusTest(maxit);
  // The end test only when asked for (stop_when, wider bounds): without it the Stepper's own
  // checks run unchanged.
  const bool custom_end = wide || static_cast<bool>(o.stop_when);
  auto stepper_ptr = custom_end ? Teuchos::rcp(new LOCA::Stepper(gd, grp, Teuchos::rcp(new EndOfRun(*iface, o.max_steps)), combo, pl))
                                : Teuchos::rcp(new LOCA::Stepper(gd, grp, combo, pl));
  LOCA::Stepper& stepper = *stepper_ptr;
  LOCA::Abstract::Iterator::IteratorStatus status = LOCA::Abstract::Iterator::Failed;
  try {
    status = stepper.run();
  } catch (const std::exception& e) {
    result.message = std::string("LOCA: ") + e.what();
  }
  auto at = [&](double v) {
    return !result.points.empty() && std::abs(result.points.back().value - v) <= 1e-9 * std::max(1.0, std::abs(v));
  };
  result.stopped_early = iface->stop_requested();
  // After stop_when the Stepper still tries to close on a bound, and may fail to: that attempt
  // is no part of the run.
  result.finished = result.stopped_early || ((status == LOCA::Abstract::Iterator::Finished) &&
                                             (at(o.stop) || (wide && (at(lo) || at(hi)))));
  if (!result.finished) {
    std::ostringstream m;
    m << result.message << (result.message.empty() ? "" : "; ") << "continuation in " << o.parameter << " stopped at " << o.parameter << " = "
      << (result.points.empty() ? o.start : result.points.back().value) << " after " << result.points.size()
      << " accepted steps (target " << o.stop << "), last residual " << result.last_residual;
    result.message = m.str();
  }
  LOCA::destroyGlobalData(gd);
  return result;
}

}  // namespace nc
