// The tracer's plane from its lenses: parameter names resolved to indices once, so that the
// options a scene or a test builds never carry a position in the parameter vector.
#include <stdexcept>

#include "neutral/neutral/neutral_curve.hpp"

namespace nc {

TracePlane trace_plane(const PdeProblem& problem, const TraceOptions& options) {
  auto index = [&](const std::string& name, const char* role) {
    const auto params = problem.parameters();
    for (size_t i = 0; i < params.size(); ++i)
      if (params[i].name == name) return static_cast<int>(i);
    throw std::invalid_argument(std::string("trace: ") + role + " '" + name + "' is not a parameter of problem " + problem.name());
  };
  TracePlane plane;
  plane.along = index(options.along, "along");
  plane.mu = index(options.solve_for, "solve_for");
  if (plane.along == plane.mu) throw std::invalid_argument("trace: along and solve_for are both '" + options.along + "'");
  return plane;
}

}  // namespace nc
