#pragma once
// Pseudo-arclength continuation of any ParametrizedSystem in one named parameter, by Trilinos
// LOCA's Stepper ("Arc Length" method) on a dense LOCA::LAPACK::Group. Step-size control and
// the passage of folds are LOCA's. Every accepted step is returned.
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "neutral/base/base_system.hpp"

namespace nc {

struct ArclengthOptions {
  std::string parameter;     // name of the continuation parameter
  double start = 0;          // its value at the starting solution
  double stop = 0;           // the run ends when it reaches this value (the bound is hit exactly)
  double initial_step = 0.01;
  double max_step = 0.05;
  double min_step = 1e-6;
  int max_steps = 500;
  double tolerance = 1e-10;  // Newton tolerance at each step (2-norm of F)
  // Called after every accepted step with the parameter value and the solution (e.g. to
  // refresh the border vectors of a bordered system).
  std::function<void(double, const Eigen::VectorXd&)> on_accept;
};

struct ContinuationPoint {
  double value;               // continuation parameter
  Eigen::VectorXd x;          // solution
};

struct ArclengthResult {
  bool finished = false;      // reached `stop`
  std::string message;
  double last_residual = 0;
  std::vector<ContinuationPoint> points;  // the start and every accepted step
};

// x0 must solve F(x0; p) = 0 with p[parameter] = options.start.
ArclengthResult continue_arclength(const ParametrizedSystem& system, const Eigen::VectorXd& x0,
                                   const std::vector<double>& p, const ArclengthOptions& options);

}  // namespace nc
