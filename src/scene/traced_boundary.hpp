#pragma once
// A boundary traced to the accuracy asked for (discretization.tolerance, issue 10, item 2) by
// the scenes that trace one (neutral_curve, sensitivity): traced at the scene's N, every row
// and switch re-converged on its check grid (neutral_errors.hpp); with a tolerance, the whole
// curve traced again at N raised along tolerance_ladder, to kTraceNCap, until the largest
// estimate meets it. A rerun, not a refinement of rows: an estimate is that of the N its rows
// were traced on.
#include <ostream>
#include <string>
#include <vector>

#include "kinds.hpp"

namespace nc {

// Each trace at N = 192 costs about 20 times the N = 64 trace (dense audits at 3/4 N).
constexpr int kTraceNCap = 192;

struct TracedBoundary {
  Grid grid;
  NeutralCurve curve;
  CurveErrors errors;  // empty where the curve has no rows
};

// `where` names the case in messages. A curve the tracer could not complete is returned as it
// is (its caller decides), with the estimates of its rows if `partial`; one that cannot meet
// the tolerance by kTraceNCap is exit 1 naming the N and the estimate reached
// (tolerance_not_met).
TracedBoundary trace_to_tolerance(const SceneInput& in, const std::vector<double>& p, const TraceOptions& o,
                                  const std::string& where, std::ostream& log, bool partial = false);

}  // namespace nc
