#include "neutral/stability/pencil.hpp"
#include "neutral/core/work_counters.hpp"

#include <type_traits>

namespace nc {

char symmetry_code(Symmetry s) { return s == Symmetry::Symmetric ? 'S' : 'A'; }

Pencil linearize(const BaseSystem& system, const BaseState& state, int variant, int first_node) {
  ++work_counters().linearizations;
  const PdeProblem& problem = system.problem();
  const Grid& g = system.grid();
  const int n = g.n_nodes(), nf = problem.n_fields(), size = nf * n;
  // Per field, the AD directions: value, d/dX, d/dY, d2/dX2, d2/dXdY, d2/dY2, d/dtau.
  enum { V = 0, X, Y, XX, XY, YY, T, kDirs };
  const int nd = kDirs * nf;
  require_directions(nd, "the linearisation of " + problem.name());
  const auto base = system.full_state(state.x, state.p);
  std::vector<Fad> p(state.p.begin(), state.p.end());
  // wall_source[row] = the wall-condition slot whose equation sits in that row, or -1.
  std::vector<int> wall_source(nf, -1);
  const std::vector<int> slots = problem.wall_rows();
  const std::vector<int> target = problem.wall_row_variants().at(variant);
  for (size_t k = 0; k < slots.size(); ++k) wall_source[target[k]] = slots[k];

  Pencil P;
  P.L0.setZero(size, size);
  P.L1.setZero(size, size);
  P.L2.setZero(size, size);
  P.B.setZero(size, size);
  const cd I(0, 1);
  std::vector<Jet<Fad>> q(nf);
  std::vector<Fad> qt(nf), r(nf), rw(nf);
  for (int i = first_node; i < n; ++i) {
    for (int f = 0; f < nf; ++f) {
      const Jet<double>& b = base[i][f];
      q[f] = Jet<Fad>(Fad(nd, kDirs * f + V, b.v), Fad(nd, kDirs * f + X, 0.0), Fad(nd, kDirs * f + Y, b.y),
                      Fad(nd, kDirs * f + XX, 0.0), Fad(nd, kDirs * f + XY, 0.0), Fad(nd, kDirs * f + YY, b.yy));
      qt[f] = Fad(nd, kDirs * f + T, 0.0);
    }
    problem.interior(p.data(), q.data(), qt.data(), r.data());
    const bool at_wall = (i == 0 || i == g.N);
    if (at_wall) problem.wall(i == 0 ? -1 : +1, p.data(), q.data(), rw.data());
    for (int row = 0; row < nf; ++row) {
      const bool bc = at_wall && wall_source[row] >= 0;
      const Fad& res = bc ? rw[wall_source[row]] : r[row];
      const int R = row * n + i;
      for (int f = 0; f < nf; ++f) {
        const double cv = res.dx(kDirs * f + V), cx = res.dx(kDirs * f + X), cy = res.dx(kDirs * f + Y);
        const double cxx = res.dx(kDirs * f + XX), cxy = res.dx(kDirs * f + XY), cyy = res.dx(kDirs * f + YY);
        P.L0.block(R, f * n, 1, n) += (cy * g.D1.row(i) + cyy * g.D2.row(i)).cast<cd>();
        P.L0(R, f * n + i) += cv;
        P.L1.block(R, f * n, 1, n) += (I * cxy) * g.D1.row(i).cast<cd>();
        P.L1(R, f * n + i) += I * cx;
        P.L2(R, f * n + i) += -cxx;
        if (!bc) P.B(R, f * n + i) = -res.dx(kDirs * f + T);
      }
    }
  }
  return P;
}

ClassPencil restrict_to_class(const Pencil& full, const PdeProblem& problem, int N, Symmetry s) {
  const int n = N + 1, nf = problem.n_fields(), mid = N / 2;
  const auto fields = problem.fields();
  std::vector<std::pair<int, int>> keep;  // (field, node) of each reduced unknown / row
  std::vector<double> sign(nf);
  for (int f = 0; f < nf; ++f) {
    const bool even = (fields[f].symmetric_parity == Parity::Even) == (s == Symmetry::Symmetric);
    sign[f] = even ? 1.0 : -1.0;
    for (int i = mid; i <= N; ++i)
      if (even || i != mid) keep.push_back({f, i});
  }
  const int m = static_cast<int>(keep.size());
  ClassPencil c;
  c.symmetry = s;
  c.expand.setZero(nf * n, m);
  c.restrict_rows.setZero(m, nf * n);
  for (int k = 0; k < m; ++k) {
    const auto [f, i] = keep[k];
    c.expand(f * n + i, k) = 1.0;
    if (i != mid) c.expand(f * n + (N - i), k) = sign[f];
    c.restrict_rows(k, f * n + i) = 1.0;
  }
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
        R(k, l) = (j == mid) ? M(row, col) : M(row, col) + sign[f] * M(row, mirror);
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

}  // namespace nc
