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

FollowResult follow_to_maximum(const Pencil& P, FollowedMode& m, double tol, int max_iterations, double K_floor) {
  FollowResult r;
  BorderedSolve s;
  for (int it = 0; it < max_iterations; ++it) {
    if (!eigen_newton(P, m, 1e-9, 12, s, r.solves)) {
      r.message = "the eigenvalue's Newton did not settle at K = " + std::to_string(m.K);
      return r;
    }
    // Omega_K and Omega_KK at the settled eigenvalue (the last solve is within 1e-9 of it).
    const cd wK = s.omega_K, wKK = second_K_derivative(P, s, m.K);
    double dK = wKK.real() < 0 ? -wK.real() / wKK.real() : (wK.real() > 0 ? 0.25 : -0.25) * m.K;
    dK = std::max(-0.25 * m.K, std::min(0.25 * m.K, dK));
    if (std::abs(dK) <= tol * std::max(1.0, m.K) && wKK.real() < 0) {
      // Converged in K: settle the eigenvalue to the full tolerance at this K.
      r.converged = eigen_newton(P, m, tol, 6, s, r.solves);
      if (!r.converged) r.message = "the eigenvalue's Newton did not settle at the optimal K";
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
  }
  r.message = "Newton in K did not converge in " + std::to_string(max_iterations) + " steps (K = " + std::to_string(m.K) + ")";
  return r;
}

}  // namespace nc
