#include "neutral/stability/mode_follower.hpp"

#include <cmath>
#include <sstream>

namespace nc {
namespace {

void set_borders(FollowedMode& m, const BorderedSolve& s) {
  m.right = s.phi / s.phi.norm();
  m.left = s.psi / s.psi.norm();
}

// Newton steps on g(Omega) = 0 at K until the update is below tol (relative to 1 + |Omega|);
// leaves the last solve in s. False if it does not settle.
bool eigen_newton(const Pencil& P, FollowedMode& m, double tol, int max_iterations, BorderedSolve& s, int& solves) {
  for (int it = 0; it < max_iterations; ++it) {
    const Eigen::VectorXcd c = m.right / m.right.squaredNorm(), b = m.left / m.left.norm();
    s = bordered_solve(P, m.omega, m.K, b, c);
    ++solves;
    if (!std::isfinite(std::abs(s.g)) || std::abs(s.psi_B_phi) == 0.0) return false;
    const cd d = -s.g / s.psi_B_phi;
    set_borders(m, s);
    m.omega += d;
    if (std::abs(d) <= tol * (1.0 + std::abs(m.omega))) return true;
  }
  return false;
}

}  // namespace

FollowResult follow_at_K(const Pencil& P, FollowedMode& m, double tol, int max_iterations) {
  FollowResult r;
  BorderedSolve s;
  r.converged = eigen_newton(P, m, tol, max_iterations, s, r.solves);
  if (!r.converged) r.message = "the eigenvalue's Newton did not settle at K = " + std::to_string(m.K);
  return r;
}

FollowResult follow_to_maximum(const Pencil& P, FollowedMode& m, double tol, int max_iterations, double K_floor, double K_ratio, bool growth_only) {
  FollowResult r;
  const double K0 = m.K;
  // One Newton on (Omega, K) together: each LU corrects the eigenvalue at K and steps K by
  // -Re Omega_K / Re Omega_KK at once. Omega_K and Omega_KK taken at an eigenvalue that is
  // off by |d| are off by O(|d|), so both errors fall together (quadratically near the
  // maximum); settling the eigenvalue to 1e-9 at every intermediate K first, and once more at
  // the end, cost about twice the LUs. The K steps wait until the eigenvalue has settled to
  // `near`: with 1e-2 a long step (e_p = 0.9, N = 64, width 36.0 -> 41.1 at nubar 0.25) moved
  // K on a half-converged eigenvalue onto another branch, and the A hump that makes the S -> A
  // switch at 0.2506 was lost.
  const double near = 1e-6;
  int stalls = 0;
  for (int it = 0; it < max_iterations; ++it) {
    const Eigen::VectorXcd c = m.right / m.right.squaredNorm(), b = m.left / m.left.norm();
    BorderedSolve s = bordered_solve(P, m.omega, m.K, b, c);
    ++r.solves;
    if (!std::isfinite(std::abs(s.g)) || std::abs(s.psi_B_phi) == 0.0) {
      r.message = "the eigenvalue's Newton did not settle at K = " + std::to_string(m.K);
      return r;
    }
    const cd d = -s.g / s.psi_B_phi;
    set_borders(m, s);
    m.omega += d;
    const double scale = 1.0 + std::abs(m.omega);
    if (std::abs(d) > near * scale) {
      if (++stalls > 12) {
        r.message = "the eigenvalue's Newton did not settle at K = " + std::to_string(m.K);
        return r;
      }
      continue;
    }
    const cd wK = s.omega_K, wKK = second_K_derivative(P, s, m.K);
    double dK = wKK.real() < 0 ? -wK.real() / wKK.real() : (wK.real() > 0 ? 0.25 : -0.25) * m.K;
    dK = std::max(-0.25 * m.K, std::min(0.25 * m.K, dK));
    // The growth's own error: what the step in K would still gain, 0.5 |Re Omega_K dK| (the
    // maximum is flat, so K itself is then known to about the square root of it).
    const bool K_settled = std::abs(dK) <= tol * std::max(1.0, m.K) || (growth_only && 0.5 * std::abs(wK.real() * dK) <= 1e-2 * tol * scale);
    if (K_settled && wKK.real() < 0 && std::abs(d) <= tol * scale) {
      r.converged = true;
      return r;
    }
    m.K += dK;
    m.omega += wK * dK + 0.5 * wKK * dK * dK;  // Taylor predictor along the branch
    if (m.K < K_floor) {
      std::ostringstream msg;
      msg << "the largest growth moved to K -> 0 (K = " << m.K << "): a long-wave onset";
      r.message = msg.str();
      return r;
    }
    if (K_ratio > 0 && std::abs(std::log(m.K / K0)) > std::log(K_ratio)) {
      std::ostringstream msg;
      msg << "the maximum left the window K0 / " << K_ratio << " .. K0 * " << K_ratio << " (K0 = " << K0 << ", K = " << m.K
          << "): another hump";
      r.message = msg.str();
      r.left_window = true;
      return r;
    }
  }
  r.message = "Newton in K did not converge in " + std::to_string(max_iterations) + " steps (K = " + std::to_string(m.K) + ")";
  return r;
}

}  // namespace nc
