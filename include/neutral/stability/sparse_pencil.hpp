#pragma once
// A class pencil (pencil.hpp) in sparse storage, for grids where uses_sparse(grid): the same
// entries as build_class_pencil, only those of the stencils stored. At fd N = 2000 a dense
// class pencil is four 4000 x 4000 complex matrices (1 GB); this one is about 30 entries a row.
#include <vector>

#include <Eigen/Sparse>

#include "neutral/stability/pencil.hpp"

namespace nc {

struct SparseClassPencil {
  Symmetry symmetry = Symmetry::Symmetric;
  Eigen::SparseMatrix<cd> L0, L1, L2, B;
  Eigen::SparseMatrix<double> expand;  // whole-grid unknowns from the class's
  Eigen::SparseMatrix<cd> L(double K) const { return L0 + K * L1 + (K * K) * L2; }
  Eigen::SparseMatrix<cd> dL(double K) const { return L1 + (2.0 * K) * L2; }
};

// stencil: stencils(grid) (grid.hpp), passed in since it costs O(N^2) to find.
SparseClassPencil build_sparse_class_pencil(const NodeLinearization& nodes, const PdeProblem& problem, const Grid& grid,
                                            const std::vector<std::vector<int>>& stencil, Symmetry s);

// The eigenvalue of the pencil at K nearest sigma (inverse_iteration.hpp, one sparse LU);
// HUGE_VAL if the factorisation or the iteration fails. Its eigenvector in *vector if given.
cd sparse_nearest_eigenvalue(const SparseClassPencil& P, double K, cd sigma, double tol, int iterations,
                             Eigen::VectorXcd* vector = nullptr);

}  // namespace nc
