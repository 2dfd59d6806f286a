#pragma once
// A few eigenvalues of a large sparse pencil A phi = lambda B phi near given shifts, by
// shift-invert Arnoldi: (A - sigma B)^-1 B has eigenvalues 1/(lambda - sigma), so the Krylov
// space of that operator, built on one sparse LU (SuiteSparse UMFPACK), finds the lambda
// nearest sigma first. Shifts come from a cheap dense solve (a coarse grid), so a fine grid
// only refines the modes already known to matter. Each returned pair has its residual
// ||A phi - lambda B phi|| / (||A|| ||phi||) below 1e-8; others are dropped.
#include <complex>
#include <vector>

#include <Eigen/Sparse>

#include "neutral/stability/spectrum.hpp"

namespace nc {

std::vector<Eigenpair> eigen_near_shifts(const Eigen::SparseMatrix<std::complex<double>>& A,
                                         const Eigen::SparseMatrix<std::complex<double>>& B,
                                         const std::vector<std::complex<double>>& shifts, int per_shift = 1,
                                         int krylov = 30);

}  // namespace nc
