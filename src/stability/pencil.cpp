#include "neutral/stability/pencil.hpp"
#include "neutral/core/work_counters.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace nc {

char symmetry_code(Symmetry s) { return s == Symmetry::Symmetric ? 'S' : 'A'; }

std::vector<Symmetry> symmetry_classes(const PdeProblem& problem) {
  if (!problem.mirror_symmetric()) return {Symmetry::Symmetric};
  return {Symmetry::Symmetric, Symmetry::Antisymmetric};
}

int class_first_node(const PdeProblem& problem, int N) { return problem.mirror_symmetric() ? N / 2 : 0; }

namespace {
// The node loop of linearize_nodes and linearize_nodes_along, on AD scalars S whose values are
// V (double, or TangentScalar carrying the tangent directions): base[i][f] the base jets,
// p the parameters, store(index, coefficient) each coefficient (an S derivative, a V).
template <class S, class V, class Store>
void node_coefficients(const BaseSystem& system, const std::vector<std::vector<Jet<V>>>& base, const std::vector<S>& p,
                       int variant, int first_node, NodeLinearization& out, Store store) {
  const PdeProblem& problem = system.problem();
  const Grid& g = system.grid();
  const int n = g.n_nodes(), nf = problem.n_fields();
  // Per field, the AD directions: value, d/dX, d/dY, d2/dX2, d2/dXdY, d2/dY2, d/dtau.
  constexpr int kDirs = NodeLinearization::kDirs;
  enum { Val = NodeLinearization::kValue, X, Y, XX, XY, YY, T };
  const int nd = kDirs * nf;
  require_directions(nd, "the linearisation of " + problem.name());
  // wall_source[row] = the wall-condition slot whose equation sits in that row, or -1.
  std::vector<int> wall_source(nf, -1);
  const std::vector<int> slots = problem.wall_rows();
  const std::vector<int> target = problem.wall_row_variants().at(variant);
  for (size_t k = 0; k < slots.size(); ++k) wall_source[target[k]] = slots[k];

  out.first_node = first_node;
  out.n_fields = nf;
  out.wall_row.assign(static_cast<size_t>(n - first_node) * nf, 0);
  std::vector<Jet<S>> q(nf);
  std::vector<S> qt(nf), r(nf), rw(nf);
  const V zero(0.0);
  for (int i = first_node; i < n; ++i) {
    for (int f = 0; f < nf; ++f) {
      const Jet<V>& b = base[i][f];
      q[f] = Jet<S>(S(nd, kDirs * f + Val, b.v), S(nd, kDirs * f + X, zero), S(nd, kDirs * f + Y, b.y),
                    S(nd, kDirs * f + XX, zero), S(nd, kDirs * f + XY, zero), S(nd, kDirs * f + YY, b.yy));
      qt[f] = S(nd, kDirs * f + T, zero);
    }
    problem.interior(p.data(), g.y(i), q.data(), qt.data(), r.data());
    const bool at_wall = (i == 0 || i == g.N);
    if (at_wall) problem.wall(i == 0 ? -1 : +1, p.data(), q.data(), rw.data());
    for (int row = 0; row < nf; ++row) {
      const bool bc = at_wall && wall_source[row] >= 0;
      const S& res = bc ? rw[wall_source[row]] : r[row];
      const size_t base_index = (static_cast<size_t>(i - first_node) * nf + row) * nf * kDirs;
      out.wall_row[static_cast<size_t>(i - first_node) * nf + row] = bc;
      for (int f = 0; f < nf; ++f)
        for (int d = 0; d < kDirs; ++d) store(base_index + f * kDirs + d, (bc && d == T) ? zero : V(res.dx(kDirs * f + d)));
    }
  }
}
}  // namespace

NodeLinearization linearize_nodes(const BaseSystem& system, const BaseState& state, int variant, int first_node) {
  ++work_counters().linearizations;
  const int n = system.grid().n_nodes(), nf = system.problem().n_fields();
  NodeLinearization out;
  out.c.assign(static_cast<size_t>(n - first_node) * nf * nf * NodeLinearization::kDirs, 0.0);
  const std::vector<Fad> p(state.p.begin(), state.p.end());
  node_coefficients(system, system.full_state(state.x, state.p), p, variant, first_node, out,
                    [&](size_t at, double c) { out.c[at] = c; });
  return out;
}

NodeTangents linearize_nodes_along(const BaseSystem& system, const BaseState& state, const std::vector<Eigen::VectorXd>& dx,
                                   const std::vector<int>& ks, int variant, int first_node) {
  ++work_counters().linearizations;
  const int nt = static_cast<int>(ks.size());
  if (nt < 1 || nt > kMaxTangents || static_cast<int>(dx.size()) != nt)
    throw std::invalid_argument("linearize_nodes_along: 1 to " + std::to_string(kMaxTangents) + " directions, one dx each");
  const PdeProblem& problem = system.problem();
  const Grid& g = system.grid();
  const int n = g.n_nodes(), nf = problem.n_fields(), nb = system.n_base_fields();
  // The base jets and parameters with their derivatives along (dx_j, e_{k_j}): the base
  // unknowns' from dx, the full fields' from base_to_full by AD (Fad, nt directions).
  const std::vector<double> p0 = system.with_unknowns(state.x, state.p);
  std::vector<Fad> pf(p0.begin(), p0.end());
  for (auto& a : pf) a = Fad(nt, a.val());  // nt directions, zero
  for (int j = 0; j < nt; ++j) {
    pf[ks[j]].fastAccessDx(j) = 1.0;
    for (size_t c = 0; c < system.constraints().size(); ++c)
      pf[system.constraints()[c].unknown_param].fastAccessDx(j) = dx[j](system.scalar_offset() + static_cast<int>(c));
  }
  auto tangent_scalar = [&](const Fad& a) {
    TangentScalar t(nt, a.val());
    for (int j = 0; j < nt; ++j) t.fastAccessDx(j) = a.dx(j);
    return t;
  };
  std::vector<Eigen::VectorXd> d1(nb), d2(nb);
  std::vector<std::vector<Eigen::VectorXd>> t1(nb), t2(nb);
  for (int k = 0; k < nb; ++k) {
    d1[k] = g.D1 * state.x.segment(k * n, n);
    d2[k] = g.D2 * state.x.segment(k * n, n);
    for (int j = 0; j < nt; ++j) {
      t1[k].push_back(g.D1 * dx[j].segment(k * n, n));
      t2[k].push_back(g.D2 * dx[j].segment(k * n, n));
    }
  }
  std::vector<std::vector<Jet<TangentScalar>>> base(n, std::vector<Jet<TangentScalar>>(nf));
  std::vector<Jet<Fad>> b(nb), q(nf);
  for (int i = first_node; i < n; ++i) {
    for (int k = 0; k < nb; ++k) {
      Fad v(nt, state.x(k * n + i)), y(nt, d1[k](i)), yy(nt, d2[k](i));
      for (int j = 0; j < nt; ++j) {
        v.fastAccessDx(j) = dx[j](k * n + i);
        y.fastAccessDx(j) = t1[k][j](i);
        yy.fastAccessDx(j) = t2[k][j](i);
      }
      b[k] = Jet<Fad>(v, Fad(0.0), y, Fad(0.0), Fad(0.0), yy);
    }
    problem.base_to_full(pf.data(), b.data(), q.data());
    for (int f = 0; f < nf; ++f)
      base[i][f] = Jet<TangentScalar>(tangent_scalar(q[f].v), TangentScalar(0.0), tangent_scalar(q[f].y), TangentScalar(0.0),
                                      TangentScalar(0.0), tangent_scalar(q[f].yy));
  }
  std::vector<TangentFad> p;
  for (const Fad& a : pf) p.emplace_back(tangent_scalar(a));
  NodeTangents out;
  const size_t size = static_cast<size_t>(n - first_node) * nf * nf * NodeLinearization::kDirs;
  out.value.c.assign(size, 0.0);
  out.along.assign(nt, NodeLinearization{});
  for (auto& d : out.along) d.c.assign(size, 0.0);
  node_coefficients(system, base, p, variant, first_node, out.value, [&](size_t at, const TangentScalar& c) {
    out.value.c[at] = c.val();
    for (int j = 0; j < nt; ++j) out.along[j].c[at] = c.dx(j);
  });
  for (auto& d : out.along) {
    d.first_node = out.value.first_node;
    d.n_fields = out.value.n_fields;
    d.wall_row = out.value.wall_row;
  }
  return out;
}

Pencil linearize(const BaseSystem& system, const BaseState& state, int variant, int first_node) {
  const NodeLinearization nodes = linearize_nodes(system, state, variant, first_node);
  const Grid& g = system.grid();
  const int n = g.n_nodes(), nf = nodes.n_fields, size = nf * n;
  using L = NodeLinearization;
  Pencil P;
  P.L0.setZero(size, size);
  P.L1.setZero(size, size);
  P.L2.setZero(size, size);
  P.B.setZero(size, size);
  const cd I(0, 1);
  for (int i = first_node; i < n; ++i)
    for (int row = 0; row < nf; ++row) {
      const bool bc = nodes.wall_row[static_cast<size_t>(i - first_node) * nf + row];
      const int R = row * n + i;
      for (int f = 0; f < nf; ++f) {
        const double cv = nodes.at(i, row, f, L::kValue), cx = nodes.at(i, row, f, L::kX), cy = nodes.at(i, row, f, L::kY);
        const double cxx = nodes.at(i, row, f, L::kXX), cxy = nodes.at(i, row, f, L::kXY), cyy = nodes.at(i, row, f, L::kYY);
        P.L0.block(R, f * n, 1, n) += (cy * g.D1.row(i) + cyy * g.D2.row(i)).cast<cd>();
        P.L0(R, f * n + i) += cv;
        P.L1.block(R, f * n, 1, n) += (I * cxy) * g.D1.row(i).cast<cd>();
        P.L1(R, f * n + i) += I * cx;
        P.L2(R, f * n + i) += -cxx;
        if (!bc) P.B(R, f * n + i) = -nodes.at(i, row, f, L::kTau);
      }
    }
  return P;
}

ClassLayout class_layout(const PdeProblem& problem, int N, Symmetry s) {
  const int nf = problem.n_fields(), mid = N / 2;
  const auto fields = problem.fields();
  ClassLayout c;
  c.sign.resize(nf);
  if (!problem.mirror_symmetric()) {
    c.mirrored = false;
    if (s == Symmetry::Symmetric)
      for (int f = 0; f < nf; ++f)
        for (int i = 0; i <= N; ++i) c.keep.push_back({f, i});
    return c;
  }
  for (int f = 0; f < nf; ++f) {
    const bool even = (fields[f].symmetric_parity == Parity::Even) == (s == Symmetry::Symmetric);
    c.sign[f] = even ? 1.0 : -1.0;
    for (int i = mid; i <= N; ++i)
      if (even || i != mid) c.keep.push_back({f, i});
  }
  return c;
}

namespace {
void set_maps(ClassPencil& c, const ClassLayout& layout, int nf, int N) {
  const int n = N + 1, mid = N / 2, m = static_cast<int>(layout.keep.size());
  c.expand.setZero(nf * n, m);
  c.restrict_rows.setZero(m, nf * n);
  for (int k = 0; k < m; ++k) {
    const auto [f, i] = layout.keep[k];
    c.expand(f * n + i, k) = 1.0;
    if (layout.adds_mirror(i, mid)) c.expand(f * n + (N - i), k) = layout.sign[f];
    c.restrict_rows(k, f * n + i) = 1.0;
  }
}
}  // namespace

ClassPencil restrict_to_class(const Pencil& full, const PdeProblem& problem, int N, Symmetry s) {
  const int n = N + 1, nf = problem.n_fields(), mid = N / 2;
  const ClassLayout layout = class_layout(problem, N, s);
  const auto& keep = layout.keep;
  const auto& sign = layout.sign;
  const int m = static_cast<int>(keep.size());
  ClassPencil c;
  c.symmetry = s;
  set_maps(c, layout, nf, N);
  // Gather instead of multiplying by the selection and expansion matrices: row k is full row
  // (f, i); column l adds full column (f', j) and, off the centreline, sign * column (f', N - j).
  auto gather = [&](const auto& M) {
    using Matrix = std::decay_t<decltype(M)>;
    Matrix R(m, m);
    for (int l = 0; l < m; ++l) {
      const auto [f, j] = keep[l];
      const int col = f * n + j, mirror = f * n + (N - j);
      for (int k = 0; k < m; ++k) {
        const int row = keep[k].first * n + keep[k].second;
        R(k, l) = layout.adds_mirror(j, mid) ? M(row, col) + sign[f] * M(row, mirror) : M(row, col);
      }
    }
    return R;
  };
  c.pencil.L0 = gather(full.L0);
  c.pencil.L1 = gather(full.L1);
  c.pencil.L2 = gather(full.L2);
  c.pencil.B = gather(full.B);
  return c;
}

ClassPencil build_class_pencil(const NodeLinearization& nodes, const PdeProblem& problem, const Grid& grid, Symmetry s) {
  const int N = grid.N, n = N + 1, nf = nodes.n_fields, mid = N / 2;
  const ClassLayout layout = class_layout(problem, N, s);
  if (nodes.first_node > class_first_node(problem, N))
    throw std::invalid_argument("build_class_pencil: the node coefficients start above the class's first node");
  const auto& keep = layout.keep;
  const auto& sign = layout.sign;
  const int m = static_cast<int>(keep.size());
  ClassPencil c;
  c.symmetry = s;
  set_maps(c, layout, nf, N);
  using L = NodeLinearization;
  // Row k = (row field, node i) of the full pencil, formed node by node as linearize forms it
  // (a row of D1 and D2 times the Y coefficients, plus the value coefficient on the diagonal),
  // then gathered as restrict_to_class gathers it: the same products and sums, entry by entry.
  Eigen::MatrixXd l0(m, m), l1(m, m), l2(m, m), b(m, m);
  std::vector<double> r0(n), r1(n), r2(n), rb(n);
  for (int k = 0; k < m; ++k) {
    const auto [row, i] = keep[k];
    for (int f = 0; f < nf; ++f) {
      const double cv = nodes.at(i, row, f, L::kValue), cx = nodes.at(i, row, f, L::kX), cy = nodes.at(i, row, f, L::kY);
      const double cxx = nodes.at(i, row, f, L::kXX), cxy = nodes.at(i, row, f, L::kXY), cyy = nodes.at(i, row, f, L::kYY);
      for (int j = 0; j < n; ++j) {
        r0[j] = cy * grid.D1(i, j) + cyy * grid.D2(i, j);
        r1[j] = cxy * grid.D1(i, j);
        r2[j] = 0.0;
        rb[j] = 0.0;
      }
      r0[i] += cv;
      r1[i] += cx;
      r2[i] = -cxx;
      if (!nodes.wall_row[static_cast<size_t>(i - nodes.first_node) * nf + row]) rb[i] = -nodes.at(i, row, f, L::kTau);
      // The columns of field f in the class: node j and, off the centreline, its mirror.
      const int first = static_cast<int>(std::lower_bound(keep.begin(), keep.end(), std::make_pair(f, -1)) - keep.begin());
      for (int l = first; l < m && keep[l].first == f; ++l) {
        const int j = keep[l].second;
        if (!layout.adds_mirror(j, mid)) {
          l0(k, l) = r0[j], l1(k, l) = r1[j], l2(k, l) = r2[j], b(k, l) = rb[j];
        } else {
          const int jm = N - j;
          l0(k, l) = r0[j] + sign[f] * r0[jm];
          l1(k, l) = r1[j] + sign[f] * r1[jm];
          l2(k, l) = r2[j] + sign[f] * r2[jm];
          b(k, l) = rb[j] + sign[f] * rb[jm];
        }
      }
    }
  }
  c.pencil.L0 = l0.cast<cd>();
  c.pencil.L1 = cd(0, 1) * l1.cast<cd>();
  c.pencil.L2 = l2.cast<cd>();
  c.pencil.B = b;
  return c;
}

}  // namespace nc
