#pragma once
// Base states and their stability pencils at the parameter points a continuation visits, kept
// for the last few points and shared by every system that needs them there (the traced
// branch, its competitors, the long-wave expansion): a point's base state is solved and its
// pencil assembled once. Each new state is solved warm from the last one.
#include <map>
#include <memory>
#include <vector>

#include "neutral/base/base_state.hpp"
#include "neutral/stability/pencil.hpp"

namespace nc {

// Throws SolveError naming the parameter and the rule if p is outside a parameter's range or
// the problem's joint rules (check_parameters).
void check_admissible(const PdeProblem& problem, const std::vector<double>& p);

// The states a cache that walks a curve's rows keeps (GradientStrand, NeutralPointChecker): the
// last row's, the warm start of the next, and the Newton iterates between.
inline constexpr size_t kStrandStates = 4;

class PencilCache {
 public:
  // capacity: the states kept (the oldest evicted). Twelve serve a trace (its branch, its
  // competitors and the Newton iterates between rows); a cache that walks a curve's rows one by
  // one (the rows' gradients and error estimates) needs a few: at N = 96 a state with its class
  // pencils is about 4 MB.
  PencilCache(const PdeProblem& problem, const Grid& grid, size_t capacity = 12);

  // The base Jacobian's LU and the columns of F_p (AD) asked for so far at one state: a
  // tangent costs one solve, and a column only the AD of its own direction (a trace moves one
  // or two of the eight parameters).
  struct Derivatives {
    Eigen::PartialPivLU<Eigen::MatrixXd> lu;
    Eigen::MatrixXd dfdp;    // size x n_params; column k holds F_{p_k} where have[k]
    std::vector<char> have;
  };
  struct Entry {
    BaseState state;
    NodeLinearization nodes;  // the AD coefficients at nodes N/2..N: read through class_pencil
    std::unique_ptr<ClassPencil> classes[2];
    std::shared_ptr<Derivatives> derivatives;  // shared with the warm start while it is this state
  };
  // The base state and pencil at p; throws SolveError outside the parameters' ranges (at once,
  // so that a predictor overshooting cuts its step instead of solving there) or if the warm
  // Newton fails.
  Entry& at(const std::vector<double>& p);
  // A base state solved elsewhere (on this cache's grid), kept as if solved here: the next
  // state is solved warm from it.
  void insert(const BaseState& state);
  const ClassPencil& class_pencil(const std::vector<double>& p, Symmetry s);
  // The class pencil of the base state moved along its tangent dx/dp_k = -F_x^-1 F_p_k
  // (implicit function theorem: AD and one LU at p) by h in parameter k.
  ClassPencil moved_class_pencil(const std::vector<double>& p, Symmetry s, int k, double h);
  Eigen::VectorXd tangent(const std::vector<double>& p, int k);
  // The exact derivatives of class_pencil(p, s) along the base tangents in parameters ks (in
  // that order): d/dh class_pencil of (x + h dx/dp_k, p + h e_k) at h = 0, by second-order AD
  // (linearize_nodes_along), no difference step.
  std::vector<Pencil> class_pencil_derivatives(const std::vector<double>& p, Symmetry s, const std::vector<int>& ks);

  const BaseSystem& system() const { return system_; }
  const PdeProblem& problem() const { return problem_; }

 private:
  const PdeProblem& problem_;
  BaseSystem system_;
  std::vector<double> key(const std::vector<double>& p) const;  // p without the base unknowns
  std::shared_ptr<Derivatives> factor(const BaseState& state);
  // F_p's columns `ks` at `state` into d, each computed once (one AD pass for the missing ones).
  void fill_columns(const BaseState& state, Derivatives& d, const std::vector<int>& ks) const;
  Entry& store(const std::vector<double>& kp, BaseState state);
  BaseState warm_solve(const std::vector<double>& p);
  void warm_from_nearest(const std::vector<double>& p);  // warm_: the cached state nearest p
  std::map<std::vector<double>, Entry> entries_;
  std::vector<std::vector<double>> order_;  // keys, oldest first: the oldest is evicted
  size_t capacity_;
  BaseState warm_;  // the last state solved and its derivatives: the next predictor and chord
  std::shared_ptr<Derivatives> warm_derivatives_;
};

}  // namespace nc
