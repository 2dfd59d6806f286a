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
  std::string message;
};

// The eigenvalue of m's branch at m.K on pencil P (of m's class): complex Newton on g(Omega) = 0.
FollowResult follow_at_K(const Pencil& P, FollowedMode& m, double tol = 1e-11, int max_iterations = 12);

// The same branch's largest growth over K: Newton in K on Re Omega_K = 0 with the eigenvalue
// kept on its branch at every K. Steps are held within 25% of K; below K_floor the maximum is
// taken as having left for K -> 0 (a long-wave onset): not converged, message says so.
FollowResult follow_to_maximum(const Pencil& P, FollowedMode& m, double tol = 1e-10, int max_iterations = 30,
                               double K_floor = 1e-3);

}  // namespace nc
