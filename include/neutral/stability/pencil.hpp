#pragma once
// The linear stability operator of a base state: for perturbations q(Y) exp(Omega tau + i K X),
//
//     L(K) q = Omega B q,      L(K) = L0 + K L1 + K^2 L2,
//
// taken by automatic differentiation of the problem's nonlinear residual (the same residual
// the base state solves), so the two can never disagree. x-derivatives enter at most twice
// and the base state does not depend on X, hence the quadratic dependence on K: the three
// matrices are assembled once per base state and dL/dK = L1 + 2 K L2 is exact. Wall rows
// carry the linearised wall conditions and have zero rows in B.
//
// Unknowns are field-major: index f * (N+1) + i for field f at node i; row f * (N+1) + i is
// the equation of field f's row at node i.
#include <complex>
#include <vector>

#include <Eigen/Dense>

#include "neutral/base/base_state.hpp"

namespace nc {

using cd = std::complex<double>;

struct Pencil {
  Eigen::MatrixXcd L0, L1, L2;
  Eigen::MatrixXd B;
  Eigen::MatrixXcd L(double K) const { return L0 + K * L1 + (K * K) * L2; }
  Eigen::MatrixXcd dL(double K) const { return L1 + (2.0 * K) * L2; }
  int size() const { return static_cast<int>(B.rows()); }
};

// variant: which of the problem's wall_row_variants() places the wall conditions. Rows of
// nodes below first_node are left zero: the symmetry classes (restrict_to_class) read only
// the rows of nodes N/2..N, so first_node = N/2 halves the cost of a pencil that is only
// restricted.
Pencil linearize(const BaseSystem& system, const BaseState& state, int variant = 0, int first_node = 0);

// What linearize scatters, before it is scattered: per node i >= first_node, row and field f,
// the AD coefficients of the residual row in the perturbation's value, X, Y, XX, XY, YY and
// tau derivatives of field f (dx(kDirs f + d) of the linearisation), and whether the row holds
// a wall condition there. The AD is the whole cost of a pencil; from these coefficients a class
// pencil is built directly (build_class_pencil below), without the full matrices.
struct NodeLinearization {
  enum { kValue = 0, kX, kY, kXX, kXY, kYY, kTau, kDirs };
  int first_node = 0, n_fields = 0;
  std::vector<double> c;      // ((i - first_node) n_fields + row) n_fields + f) kDirs + d
  std::vector<char> wall_row; // (i - first_node) n_fields + row: the row holds a wall condition
  double at(int i, int row, int f, int d) const {
    return c[((static_cast<size_t>(i - first_node) * n_fields + row) * n_fields + f) * kDirs + d];
  }
};
NodeLinearization linearize_nodes(const BaseSystem& system, const BaseState& state, int variant = 0, int first_node = 0);

// The same coefficients and their exact derivatives along base-state directions: direction j
// moves the state by dx[j] and parameter ks[j] by one (dx[j] = dx/dp_{ks[j]}, the tangent, for
// the derivative in that parameter). Second-order AD (TangentFad) in one pass over the nodes;
// up to kMaxTangents directions. The coefficients are linear in the pencil, so
// build_class_pencil(along[j]) is the class pencil's exact derivative.
struct NodeTangents {
  NodeLinearization value;
  std::vector<NodeLinearization> along;
};
NodeTangents linearize_nodes_along(const BaseSystem& system, const BaseState& state, const std::vector<Eigen::VectorXd>& dx,
                                   const std::vector<int>& ks, int variant = 0, int first_node = 0);

// Symmetry classes under Y -> -Y: Symmetric (fields with their declared parity, e.g. the
// symmetric density waves of granular flow: u, nu, T even, v odd) and Antisymmetric (all
// parities flipped). A problem without the symmetry (PdeProblem::mirror_symmetric() false)
// has one class, the whole grid, under the name Symmetric, and an empty Antisymmetric class:
// every loop over the two classes then sees the one.
enum class Symmetry { Symmetric, Antisymmetric };
char symmetry_code(Symmetry s);  // 'S' or 'A'
// The classes that hold modes: S and A, or S alone for a problem without the symmetry.
std::vector<Symmetry> symmetry_classes(const PdeProblem& problem);
// The lowest node a class pencil reads: the centreline N/2 (half grid), or 0 without the symmetry.
int class_first_node(const PdeProblem& problem, int N);

// The restriction of the pencil to one symmetry class on the half grid Y >= 0: unknowns and
// rows at nodes N/2..N, except the centreline node of fields odd in that class (zero there).
// expand maps half-grid unknowns to the whole grid. Without the symmetry the one class is the
// whole pencil (expand the identity).
struct ClassPencil {
  Symmetry symmetry;
  Pencil pencil;
  Eigen::MatrixXd expand;   // (n_fields (N+1)) x (reduced size)
  Eigen::MatrixXd restrict_rows;  // reduced rows x full rows (a selection)
};

// The reduced unknowns (and rows) of class s on the half grid: (field, node) pairs in field-major
// order, and the sign of each field's mirror image.
struct ClassLayout {
  std::vector<std::pair<int, int>> keep;
  std::vector<double> sign;
  bool mirrored = true;  // false: the whole grid, no mirror images
  // Whether column (field, node j) adds its mirror image's column.
  bool adds_mirror(int j, int mid) const { return mirrored && j != mid; }
};
ClassLayout class_layout(const PdeProblem& problem, int N, Symmetry s);

ClassPencil restrict_to_class(const Pencil& full, const PdeProblem& problem, int N, Symmetry s);

// The same class pencil from the node coefficients (first_node <= N/2), equal entry by entry
// to restrict_to_class(linearize(...)) (the same products and sums, in the same order) at a
// fraction of the cost: no full matrices are formed.
ClassPencil build_class_pencil(const NodeLinearization& nodes, const PdeProblem& problem, const Grid& grid, Symmetry s);

}  // namespace nc
