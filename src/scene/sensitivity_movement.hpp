#pragma once
// The sensitivity scene's answer from one curve (issue 13): the boundary traced at the scene's
// values, its gradient in every material and wall parameter at every row, and from it how far
// the most stable point and each switch move per `delta` of each parameter
// (boundary_movement.hpp). Renders movement.csv, reference.csv and, for the values listed
// under sensitivity.<p>, prediction.csv: the reference curve moved to each value to first order
// (the families plot draws it beside the traced family). It writes nothing itself: it may run on
// any rank (parallel_cases.hpp), and rank 0 writes.
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinds.hpp"

namespace nc {

// values: the listed values of each parameter (the families); returns summary.json's
// "reference" and "movement" entries, the largest error estimate written ("error") and the
// files ("files": name -> content).
nlohmann::json sensitivity_movement(const SceneInput& in, const std::vector<double>& p, TraceOptions o, double delta,
                                    const std::map<std::string, std::vector<double>>& values, std::ostream& log);

}  // namespace nc
