#pragma once
// The steady, X-independent base state of a PdeProblem on a Grid, as the nonlinear system
// F(x; p) = 0. Unknowns x = [base field 0 at nodes 0..N, base field 1 ..., base unknown
// parameters]; rows: the problem's base_rows at interior nodes, its wall rows at the walls,
// then one integral constraint per base unknown parameter. The Jacobian and dF/dp come from
// automatic differentiation of the problem's residual: nothing is differentiated by hand.
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include "neutral/core/problem.hpp"
#include "neutral/discretization/grid.hpp"

namespace nc {

// A nonlinear system F(x; p) = 0 with named parameters, as the continuation layer sees it.
class ParametrizedSystem {
 public:
  virtual ~ParametrizedSystem() = default;
  virtual int size() const = 0;
  virtual std::vector<std::string> parameter_names() const = 0;
  // p holds every parameter; returns false if F cannot be evaluated there (out of domain).
  virtual bool residual(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::VectorXd& f) const = 0;
  virtual bool jacobian(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::MatrixXd& J) const = 0;
  // The same Jacobian in sparse storage, for systems whose Jacobian is sparse enough that a
  // dense one would dominate the cost (false: not offered; Newton then forms the dense one).
  virtual bool sparse_jacobian(const Eigen::VectorXd& /*x*/, const std::vector<double>& /*p*/,
                               Eigen::SparseMatrix<double>& /*J*/) const {
    return false;
  }
  virtual bool prefers_sparse() const { return false; }
  // dF/dp_k at (x, p), where the system has it cheaper or more exactly than a difference of
  // residuals (false: the continuation differences F itself).
  virtual bool parameter_derivative(const Eigen::VectorXd& /*x*/, const std::vector<double>& /*p*/, int /*k*/,
                                    Eigen::VectorXd& /*dfdp*/) const {
    return false;
  }
};

class BaseSystem : public ParametrizedSystem {
 public:
  BaseSystem(const PdeProblem& problem, Grid grid);

  int size() const override { return n_base_ * grid_.n_nodes() + n_scalar_; }
  std::vector<std::string> parameter_names() const override;
  bool residual(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::VectorXd& f) const override;
  bool jacobian(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::MatrixXd& J) const override;
  // Jacobian and the derivative of F with respect to every parameter (columns in parameter order).
  bool jacobian(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::MatrixXd& J, Eigen::MatrixXd* dfdp) const;
  // What a caller asks for, and no more AD directions than that: the Jacobian if J, and the
  // columns of dF/dp listed (into *dfdp, size() x n_params, the others zero). Equal entry by
  // entry to what jacobian() computes with every direction seeded.
  bool derivatives(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::MatrixXd* J,
                   const std::vector<int>& columns, Eigen::MatrixXd* dfdp) const;
  // The same with J sparse (only the stencils' entries; uses_sparse grids).
  bool sparse_derivatives(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::SparseMatrix<double>* J,
                          const std::vector<int>& columns, Eigen::MatrixXd* dfdp) const;
  bool sparse_jacobian(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::SparseMatrix<double>& J) const override {
    return sparse_derivatives(x, p, &J, {}, nullptr);
  }
  bool prefers_sparse() const override { return uses_sparse(grid_); }
  // The parameters that are not base unknowns: the columns dF/dp can have.
  std::vector<int> given_parameters() const;

  // Newton's starting point from the problem's guess; writes the guessed unknown parameters into p.
  Eigen::VectorXd guess(std::vector<double>& p) const;
  // The parameter vector with the base unknowns taken from x.
  std::vector<double> with_unknowns(const Eigen::VectorXd& x, const std::vector<double>& p) const;
  // Full-state jets at every node (value, d/dY, d2/dY2; X-derivatives zero): q[i][f].
  std::vector<std::vector<Jet<double>>> full_state(const Eigen::VectorXd& x, const std::vector<double>& p) const;

  const Grid& grid() const { return grid_; }
  const PdeProblem& problem() const { return problem_; }
  int n_base_fields() const { return n_base_; }
  int scalar_offset() const { return n_base_ * grid_.n_nodes(); }
  const std::vector<BaseConstraint>& constraints() const { return constraints_; }

 private:
  template <class S>
  void node_residual(int i, const S* p, const Jet<S>* b, S* out) const;
  // Both derivatives(): the entries of J go to J or, if J is null, to triplets.
  bool derivatives_into(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::MatrixXd* J,
                        std::vector<Eigen::Triplet<double>>* triplets, const std::vector<int>& columns,
                        Eigen::MatrixXd* dfdp) const;

  const PdeProblem& problem_;
  Grid grid_;
  int n_base_, n_scalar_;
  std::vector<int> rows_;
  std::vector<bool> wall_row_;
  std::vector<BaseConstraint> constraints_;
  std::vector<std::vector<int>> stencils_;  // uses_sparse grids only
};

struct NewtonOptions {
  double tolerance = 1e-10;           // on the max-norm of F
  double roundoff_tolerance = 1e-7;   // F below this and a negligible full step also count as converged
  int max_iterations = 30;
  // The round-off floor measured by the componentwise backward error max_i |F_i| / (|J| |x|)_i
  // (J from the last step): the residual relative to the size of the terms that make up each
  // row. Round-off leaves about 1e-16 of it whatever the row scale, while the absolute F of a
  // Chebyshev grid does not fall below about 1e-16 max |D2| |x|: 6e-7 at N = 300, 1e-5 at
  // N = 500 (docs/accuracy.md). Below this, a stalled full step or a failed line search is
  // convergence, as F < roundoff_tolerance is.
  double relative_roundoff_tolerance = 1e-11;
};

struct NewtonResult {
  bool converged = false;
  int iterations = 0;
  double residual = 0;                  // last max-norm of F
  double relative_residual = HUGE_VAL;  // last max_i |F_i| / (|J| |x|)_i (HUGE_VAL before any Jacobian)
  std::vector<double> residual_history; // max-norm of F before each step and at the end
  std::string message;
};

// Damped Newton on F(x; p) = 0 from x; the solution is left in x.
NewtonResult solve_newton(const ParametrizedSystem& system, Eigen::VectorXd& x, const std::vector<double>& p,
                          const NewtonOptions& options = {});

}  // namespace nc
