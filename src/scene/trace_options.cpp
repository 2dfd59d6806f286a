// The `neutral:` keys of the scenes that trace stability boundaries (neutral_curve,
// sensitivity), declared and read in one place.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "kinds.hpp"

namespace nc {

namespace {
// A default of TraceOptions as the schema prints it.
std::string shown_default(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}
}  // namespace

// The defaults of the tracer's own options are TraceOptions' (written once, there); the K grid
// is the scene's, declared here.
std::vector<KeySpec> neutral_trace_keys(const PdeProblem& problem) {
  const TraceOptions d;
  const KeySpec along = parameter_key(problem, "neutral.along", presentation_of(problem).along, "the parameter the curve is traced along");
  const KeySpec mu = parameter_key(problem, "neutral.solve_for", presentation_of(problem).solve_for,
                                   "the parameter solved for at each point (stable below its critical value)");
  KeySpec from{"neutral.from", KeyType::Number};
  from.help = "start of the range of `along`";
  KeySpec to{"neutral.to", KeyType::Number};
  to.help = "end of the range of `along`";
  KeySpec at{"neutral.at", KeyType::Number};
  at.list_allowed = true;
  at.default_text = "[]";
  at.help = "values of `along` within [from, to] where the curve gets a row of its own, solved there by the neutral "
            "point's Newton (not interpolated); listed in summary.json under cases[].at";
  const KeySpec nk = integer_key("neutral.n_K", "24", 5, 1000, "wavenumbers of the start scan and the audits (geometric from K_min to K_max)");
  return {along, mu, from, to,
          positive_key("neutral.mu_min", shown_default(d.mu_min), "lower end of the bracket for the first critical value"),
          positive_key("neutral.mu_max", shown_default(d.mu_max), "upper end of the bracket for the first critical value"),
          positive_key("neutral.chunk", shown_default(d.chunk), "audits (full spectra at 3/4 N) every chunk in `along`"),
          positive_key("neutral.max_step", shown_default(d.max_step), "largest arclength step"),
          positive_key("neutral.K_min", "0.01", "smallest K of the scan and the audits"),
          positive_key("neutral.K_max", "8", "largest K of the scan and the audits"), nk,
          positive_key("neutral.long_wave_K", shown_default(d.long_wave_K), "an optimal K below this is a long-wave onset"),
          at, tolerance_key()};
}

void check_trace_keys(const SceneInput& in) {
  check_parameter_key(in, "neutral.along");
  check_parameter_key(in, "neutral.solve_for");
  if (in.file.string("neutral.along") == in.file.string("neutral.solve_for"))
    in.file.fail("neutral.solve_for", "'neutral.solve_for' must differ from 'neutral.along'");
  // Each value of neutral.at inside the traced range, refused at the value itself.
  if (const auto at = in.file.find("neutral.at")) {
    const double from = in.file.number("neutral.from"), to = in.file.number("neutral.to");
    const bool by_set = in.file.where("neutral.at").rfind("--set ", 0) == 0;
    auto check = [&](const YAML::Node& e) {
      double v = 0;
      if (!parse_number(e, v) || (v >= std::min(from, to) && v <= std::max(from, to))) return;
      std::ostringstream m;
      m << "'neutral.at' = " << e.Scalar() << " is outside the traced range: it must lie between neutral.from = " << from
        << " and neutral.to = " << to;
      if (by_set || e.Mark().line < 0) in.file.fail("neutral.at", m.str());
      in.file.fail_at(e, m.str());
    };
    if (at->IsSequence())
      for (size_t i = 0; i < at->size(); ++i) check((*at)[i]);
    else
      check(*at);
  }
}

TraceOptions read_trace_options(const SceneInput& in) {
  TraceOptions o;
  const auto& f = in.file;
  o.along = f.string("neutral.along");
  o.solve_for = f.string("neutral.solve_for");
  o.from = f.number("neutral.from");
  o.to = f.number("neutral.to");
  o.mu_min = f.number("neutral.mu_min");
  o.mu_max = f.number("neutral.mu_max");
  o.chunk = f.number("neutral.chunk");
  o.max_step = f.number("neutral.max_step");
  o.long_wave_K = f.number("neutral.long_wave_K");
  o.at = f.numbers("neutral.at");
  const double kmin = f.number("neutral.K_min"), kmax = f.number("neutral.K_max");
  const int nk = f.integer("neutral.n_K");
  for (int k = 0; k < nk; ++k) o.K_grid.push_back(kmin * std::pow(kmax / kmin, static_cast<double>(k) / (nk - 1)));
  return o;
}

}  // namespace nc
