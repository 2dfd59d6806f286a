#include "neutral/discretization/grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nc {

std::string Grid::describe() const {
  if (method == Method::Chebyshev) return "chebyshev N=" + std::to_string(N);
  return "fd order " + std::to_string(fd_order) + " N=" + std::to_string(N);
}

std::vector<std::vector<int>> stencils(const Grid& grid) {
  std::vector<std::vector<int>> out(grid.n_nodes());
  for (int i = 0; i < grid.n_nodes(); ++i)
    for (int j = 0; j < grid.n_nodes(); ++j)
      if (grid.D1(i, j) != 0.0 || grid.D2(i, j) != 0.0 || i == j) out[i].push_back(j);
  return out;
}

Grid make_chebyshev_grid(int N) {
  if (N < 4) throw std::invalid_argument("chebyshev grid needs N >= 4");
  Grid g;
  g.method = Method::Chebyshev;
  g.N = N;
  const int n = N + 1;
  g.y.resize(n);
  Eigen::VectorXd bw(n);
  for (int j = 0; j < n; ++j) {
    g.y(j) = -0.5 * std::cos(M_PI * j / N);
    bw(j) = ((j % 2) ? -1.0 : 1.0) * ((j == 0 || j == N) ? 0.5 : 1.0);
  }
  // Exact symmetry of the node set, so that parity splits are exact.
  for (int j = 0; j <= N / 2; ++j) g.y(N - j) = -g.y(j);
  if (N % 2 == 0) g.y(N / 2) = 0.0;
  g.D1.setZero(n, n);
  for (int i = 0; i < n; ++i) {
    double diag = 0;
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      g.D1(i, j) = (bw(j) / bw(i)) / (g.y(i) - g.y(j));
      diag -= g.D1(i, j);
    }
    g.D1(i, i) = diag;
  }
  g.D2 = g.D1 * g.D1;
  // Clenshaw-Curtis weights on [-1, 1], scaled to [-1/2, 1/2].
  g.w.setZero(n);
  for (int j = 0; j < n; ++j) {
    const double theta = M_PI * j / N;
    double s = 0;
    const int kmax = N / 2;
    for (int k = 1; k <= kmax; ++k) {
      const double b = (k == N / 2 && N % 2 == 0) ? 1.0 : 2.0;
      s += b * std::cos(2.0 * k * theta) / (4.0 * k * k - 1.0);
    }
    const double c = (j == 0 || j == N) ? 1.0 : 2.0;
    g.w(j) = 0.5 * c / N * (1.0 - s);
  }
  return g;
}

Eigen::MatrixXd fornberg_weights(double z, const Eigen::VectorXd& x, int m) {
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, m + 1);
  double c1 = 1.0, c4 = x(0) - z;
  c(0, 0) = 1.0;
  for (int i = 1; i < n; ++i) {
    const int mn = std::min(i, m);
    double c2 = 1.0;
    const double c5 = c4;
    c4 = x(i) - z;
    for (int j = 0; j < i; ++j) {
      const double c3 = x(i) - x(j);
      c2 *= c3;
      if (j == i - 1) {
        for (int k = mn; k >= 1; --k) c(i, k) = c1 * (k * c(i - 1, k - 1) - c5 * c(i - 1, k)) / c2;
        c(i, 0) = -c1 * c5 * c(i - 1, 0) / c2;
      }
      for (int k = mn; k >= 1; --k) c(j, k) = (c4 * c(j, k) - k * c(j, k - 1)) / c3;
      c(j, 0) = c4 * c(j, 0) / c3;
    }
    c1 = c2;
  }
  return c;
}

namespace {
// Fills row i of D with the derivative of order `deriv` on a stencil of `width` points,
// centred where possible and shifted inside the grid near the walls.
void fill_row(Eigen::MatrixXd& D, const Eigen::VectorXd& y, int i, int width, int deriv) {
  const int n = static_cast<int>(y.size());
  int start = i - width / 2;
  start = std::max(0, std::min(start, n - width));
  const Eigen::VectorXd xs = y.segment(start, width);
  const Eigen::MatrixXd c = fornberg_weights(y(i), xs, deriv);
  for (int j = 0; j < width; ++j) D(i, start + j) = c(j, deriv);
}
}  // namespace

double interpolate(const Grid& g, const Eigen::VectorXd& f, double y) {
  const int n = g.n_nodes();
  if (g.method == Method::Chebyshev) {
    double num = 0, den = 0;
    for (int j = 0; j < n; ++j) {
      if (y == g.y(j)) return f(j);
      const double w = ((j % 2) ? -1.0 : 1.0) * ((j == 0 || j == g.N) ? 0.5 : 1.0) / (y - g.y(j));
      num += w * f(j);
      den += w;
    }
    return num / den;
  }
  const int width = g.fd_order + 1;
  int start = static_cast<int>(std::floor((y + 0.5) * g.N)) - width / 2 + 1;
  start = std::max(0, std::min(start, n - width));
  const Eigen::MatrixXd c = fornberg_weights(y, g.y.segment(start, width), 0);
  return c.col(0).dot(f.segment(start, width));
}

double resolution_tail(const Grid& g, const Eigen::VectorXd& f) {
  const int N = g.N;
  if (g.method == Method::Chebyshev) {
    // a_k = (2/N) sum'' f_j cos(pi j k / N), ends halved (node order only flips odd signs).
    double largest = 0, tail = 0;
    for (int k = 0; k <= N; ++k) {
      double a = 0;
      for (int j = 0; j <= N; ++j) a += ((j == 0 || j == N) ? 0.5 : 1.0) * f(j) * std::cos(M_PI * j * k / N);
      a = std::abs(a) * ((k == 0 || k == N) ? 1.0 : 2.0) / N;
      largest = std::max(largest, a);
      if (k >= N - 2) tail = std::max(tail, a);
    }
    return largest > 0 ? tail / largest : 0.0;
  }
  const int width = g.fd_order + 1, n_even = N / 2 + 1;
  if (n_even < width) return 1.0;  // too few nodes to say anything: not resolved
  Eigen::VectorXd ye(n_even), fe(n_even);
  for (int j = 0; j < n_even; ++j) ye(j) = g.y(2 * j), fe(j) = f(2 * j);
  double diff = 0;
  for (int i = 1; i < N; i += 2) {
    const int start = std::max(0, std::min(i / 2 - width / 2 + 1, n_even - width));
    const Eigen::MatrixXd c = fornberg_weights(g.y(i), ye.segment(start, width), 0);
    diff = std::max(diff, std::abs(c.col(0).dot(fe.segment(start, width)) - f(i)));
  }
  const double scale = f.lpNorm<Eigen::Infinity>();
  return scale > 0 ? diff / scale : 0.0;
}

double error_factor(const Grid& g) {
  if (g.method == Method::Chebyshev) return 2.0;
  // Richardson at half the nominal order, at least 2, and 2.5 times that: at N = 64 (order 4)
  // the difference to 1.5 N under-states the true error of u_wall at point A by 2.3 (the
  // convergence of fd is not yet monotone there; docs/accuracy.md).
  return 2.5 * std::max(2.0, 1.0 / (1.0 - std::pow(1.5, -0.5 * g.fd_order)));
}

double base_state_floor(const Grid& g) { return 1e-15 * g.N * g.N; }
double eigenvalue_floor(const Grid& g) { return 1e-14 * g.N * g.N; }

Grid make_fd_grid(int N, int order) {
  if (order < 2 || order % 2) throw std::invalid_argument("fd order must be even and >= 2");
  if (N < order + 2) throw std::invalid_argument("fd grid needs N >= order + 2");
  if (N % 2) throw std::invalid_argument("fd grid needs an even N (Simpson weights)");
  Grid g;
  g.method = Method::FiniteDifference;
  g.N = N;
  g.fd_order = order;
  const int n = N + 1;
  g.y.resize(n);
  for (int j = 0; j < n; ++j) g.y(j) = -0.5 + static_cast<double>(j) / N;
  for (int j = 0; j <= N / 2; ++j) g.y(N - j) = -g.y(j);
  g.y(N / 2) = 0.0;
  g.D1.setZero(n, n);
  g.D2.setZero(n, n);
  for (int i = 0; i < n; ++i) {
    fill_row(g.D1, g.y, i, order + 1, 1);
    const bool centred = (i - order / 2 >= 0) && (i + order / 2 <= N);
    fill_row(g.D2, g.y, i, centred ? order + 1 : order + 2, 2);
  }
  const double h = 1.0 / N;
  g.w.resize(n);
  for (int j = 0; j < n; ++j) g.w(j) = h / 3.0 * ((j == 0 || j == N) ? 1.0 : (j % 2 ? 4.0 : 2.0));
  return g;
}

}  // namespace nc
