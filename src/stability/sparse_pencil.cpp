#include "neutral/stability/sparse_pencil.hpp"

#include <stdexcept>

#include <Eigen/UmfPackSupport>

#include "neutral/core/work_counters.hpp"
#include "neutral/stability/inverse_iteration.hpp"

namespace nc {

SparseClassPencil build_sparse_class_pencil(const NodeLinearization& nodes, const PdeProblem& problem, const Grid& grid,
                                            const std::vector<std::vector<int>>& stencil, Symmetry s) {
  const int N = grid.N, n = N + 1, nf = nodes.n_fields, mid = N / 2;
  if (nodes.first_node > mid)
    throw std::invalid_argument("build_sparse_class_pencil: the node coefficients start above the centreline");
  const ClassLayout layout = class_layout(problem, N, s);
  const int m = static_cast<int>(layout.keep.size());
  // column[f n + j]: the class unknown of field f at node j >= mid, -1 where the class has none
  // (the centreline value of a field odd in the class, zero there).
  std::vector<int> column(static_cast<size_t>(nf) * n, -1);
  for (int l = 0; l < m; ++l) column[layout.keep[l].first * n + layout.keep[l].second] = l;
  using L = NodeLinearization;
  using T = Eigen::Triplet<double>;
  std::vector<T> t0, t1, t2, tb;
  // As build_class_pencil: row k = (row field, node i) of the full pencil, a node's column j
  // below the centreline folded onto its mirror N - j with the field's sign.
  for (int k = 0; k < m; ++k) {
    const auto [row, i] = layout.keep[k];
    const bool wall = nodes.wall_row[static_cast<size_t>(i - nodes.first_node) * nf + row];
    for (int f = 0; f < nf; ++f) {
      const double cv = nodes.at(i, row, f, L::kValue), cx = nodes.at(i, row, f, L::kX), cy = nodes.at(i, row, f, L::kY);
      const double cxx = nodes.at(i, row, f, L::kXX), cxy = nodes.at(i, row, f, L::kXY), cyy = nodes.at(i, row, f, L::kYY);
      const double ct = wall ? 0.0 : -nodes.at(i, row, f, L::kTau);
      for (int j : stencil[i]) {
        const bool fold = layout.mirrored && j < mid;  // a problem without the symmetry keeps every node
        const int l = column[f * n + (fold ? N - j : j)];
        if (l < 0) continue;
        const double sg = fold ? layout.sign[f] : 1.0;
        const bool diag = j == i;
        const double r0 = cy * grid.D1(i, j) + cyy * grid.D2(i, j) + (diag ? cv : 0.0);
        const double r1 = cxy * grid.D1(i, j) + (diag ? cx : 0.0);
        if (r0 != 0.0) t0.emplace_back(k, l, sg * r0);
        if (r1 != 0.0) t1.emplace_back(k, l, sg * r1);
        if (diag && cxx != 0.0) t2.emplace_back(k, l, -sg * cxx);
        if (diag && ct != 0.0) tb.emplace_back(k, l, sg * ct);
      }
    }
  }
  auto assemble = [&](const std::vector<T>& t, cd factor) {
    Eigen::SparseMatrix<double> M(m, m);
    M.setFromTriplets(t.begin(), t.end());
    Eigen::SparseMatrix<cd> C = M.cast<cd>() * factor;
    C.makeCompressed();
    return C;
  };
  SparseClassPencil c;
  c.symmetry = s;
  c.L0 = assemble(t0, 1.0);
  c.L1 = assemble(t1, cd(0, 1));
  c.L2 = assemble(t2, 1.0);
  c.B = assemble(tb, 1.0);
  std::vector<T> te;
  for (int l = 0; l < m; ++l) {
    const auto [f, j] = layout.keep[l];
    te.emplace_back(f * n + j, l, 1.0);
    if (layout.adds_mirror(j, mid)) te.emplace_back(f * n + (N - j), l, layout.sign[f]);
  }
  c.expand.resize(nf * n, m);
  c.expand.setFromTriplets(te.begin(), te.end());
  return c;
}

cd sparse_nearest_eigenvalue(const SparseClassPencil& P, double K, cd sigma, double tol, int iterations,
                             Eigen::VectorXcd* vector) {
  ++work_counters().sparse_lus;
  Eigen::SparseMatrix<cd> M = P.L(K) - sigma * P.B;
  M.makeCompressed();
  const Eigen::UmfPackLU<Eigen::SparseMatrix<cd>> lu(M);
  if (lu.info() != Eigen::Success) return cd(HUGE_VAL, 0);
  return inverse_iteration(lu, P.B, sigma, tol, iterations, vector);
}

}  // namespace nc
