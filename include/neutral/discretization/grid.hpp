#pragma once
// Collocation grids on Y in [-1/2, 1/2] with differentiation matrices and quadrature weights.
//
//  - chebyshev: Gauss-Lobatto points Y_j = -cos(pi j / N)/2, j = 0..N; D1 from the barycentric
//    formula, D2 = D1^2; Clenshaw-Curtis weights. Error falls exponentially in N.
//  - fd: N+1 equally spaced points; D1, D2 by Fornberg's weights on stencils of order+1 points
//    (order+2 for D2 where the stencil is one-sided), so both are O(h^order); composite
//    Simpson weights (O(h^4); N must be even).
// Nodes are in increasing Y; node 0 is the wall Y = -1/2, node N the wall Y = +1/2. The node
// set is symmetric: Y_{N-j} = -Y_j.
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace nc {

enum class Method { Chebyshev, FiniteDifference };

struct Grid {
  Method method = Method::Chebyshev;
  int N = 0;          // number of intervals; N+1 nodes
  int fd_order = 0;   // finite-difference order (fd only)
  Eigen::VectorXd y;  // nodes
  Eigen::MatrixXd D1, D2;
  Eigen::VectorXd w;  // quadrature weights, sum = 1

  int n_nodes() const { return N + 1; }
  std::string describe() const;
};

// Finite-difference grids above this N are solved through sparse matrices: the base Newton by
// a sparse LU (UMFPACK), spectra by shift-invert Arnoldi from a coarse dense solve
// (sparse_dispersion.hpp). Dense ones cost O((n_fields N)^3) time and (n_fields N)^2 memory:
// a base Jacobian at N = 2000 took 30 s, a class pencil 250 MB. Below it the dense path stays,
// with the numbers the tests pin. Chebyshev matrices are dense whatever the storage.
constexpr int kSparseFrom = 400;
inline bool uses_sparse(const Grid& g) { return g.method == Method::FiniteDifference && g.N > kSparseFrom; }
// Per node i, the columns j where D1(i, j) or D2(i, j) is not zero (the stencil of node i).
std::vector<std::vector<int>> stencils(const Grid& grid);

Grid make_chebyshev_grid(int N);
Grid make_fd_grid(int N, int order);

// The value at y of the grid function f: barycentric interpolation (chebyshev) or the local
// polynomial of the fd stencil (fd).
double interpolate(const Grid& grid, const Eigen::VectorXd& f, double y);

// How well the grid resolves f, relative to max |f| (0: resolved to round-off, order 1: not at
// all). Chebyshev: the largest of the last three Chebyshev coefficients over the largest
// coefficient. Finite differences: the largest difference at the odd nodes between f and the
// fd-order interpolant of f on the even nodes alone (the error of the grid of N/2 intervals).
double resolution_tail(const Grid& grid, const Eigen::VectorXd& f);

// From the difference d between a quantity on grid N and on check_grid(N) to an estimate of the
// error on N: Chebyshev 2 d (spectral: the 1.5 N value is far better, the 2 covers the part
// it still misses); fd of order p, 2.5 max(2, 1 / (1 - 1.5^(-p/2))) d (5 d for order 4):
// Richardson with half the nominal order, since the Simpson weights and one-sided wall stencils
// keep coarse grids below it, and 2.5 for the values whose convergence is not yet monotone
// (measured at N = 64, order 4: u_wall at point A, e_w = 0.5, true error 2.3 times the
// Richardson estimate; docs/accuracy.md).
double error_factor(const Grid& grid);
// Round-off floors of relative errors on grid N (measured, docs/accuracy.md): base-state
// summaries 1e-15 N^2, eigenvalues 1e-14 N^2 (the conditioning of D2 grows like N^4).
double base_state_floor(const Grid& grid);
double eigenvalue_floor(const Grid& grid);

// Fornberg's finite-difference weights: c(j, m) is the weight of node x[j] in the m-th
// derivative at z, for m = 0..max_order.
Eigen::MatrixXd fornberg_weights(double z, const Eigen::VectorXd& x, int max_order);

}  // namespace nc
