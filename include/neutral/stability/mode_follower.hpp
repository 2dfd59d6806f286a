#pragma once
// One eigenvalue branch followed without a spectrum: from a warm eigenvalue, K and eigenvectors
// (the previous point's), Newton on the bordered system gives the eigenvalue at a new base
// state, and Newton in K on Re Omega_K = 0 (Omega_KK exact, bordered.hpp) its largest growth
// over K. A few LU factorisations of the class pencil instead of a dense QZ per K.
#include <string>

#include "neutral/stability/bordered.hpp"

namespace nc {

struct FollowedMode {
  Symmetry symmetry = Symmetry::Symmetric;
  double K = 0;                  // the wavenumber (optimal K after follow_to_maximum)
  cd omega;                      // the eigenvalue at K
  Eigen::VectorXcd right, left;  // eigenvectors in the class (half grid): the next borders
  double growth() const { return omega.real(); }
};

struct FollowResult {
  bool converged = false;
  int solves = 0;                // bordered LU factorisations
  bool left_window = false;      // the maximum moved beyond K_ratio (another hump, not this one)
  std::string message;
};

// The eigenvalue of m's branch at m.K on pencil P (of m's class): complex Newton on g(Omega) = 0.
FollowResult follow_at_K(const Pencil& P, FollowedMode& m, double tol = 1e-11, int max_iterations = 12);

// The same branch's largest growth over K: Newton on the eigenvalue and on Re Omega_K = 0
// together, the eigenvalue kept on its branch. Steps are held within 25% of K; below K_floor
// the maximum is taken as having left for K -> 0 (a long-wave onset), and with K_ratio > 0 a
// maximum beyond [K0 / K_ratio, K0 K_ratio] of the starting K0 as another hump: either way not
// converged, and the message says so. Converged: the eigenvalue's last correction <= tol
// (1 + |Omega|) and |dK| <= tol max(1, K); with growth_only, instead of the second, the growth
// the K step would still gain <= 0.01 tol (1 + |Omega|): the growth is then as exact, K known
// only to about sqrt(tol / |Re Omega_KK|) and Im Omega to the wave speed times that (a
// competitor's sign test needs the growth; one LU less per follow).
FollowResult follow_to_maximum(const Pencil& P, FollowedMode& m, double tol = 1e-10, int max_iterations = 30,
                               double K_floor = 1e-3, double K_ratio = 0, bool growth_only = false);

}  // namespace nc
