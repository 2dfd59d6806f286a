#pragma once
// The long-wave expansion of the mass mode of a pencil L(K) = L0 + K L1 + K^2 L2, B.
//
// A conserved quantity gives L0 a null vector q0: Omega(0) = 0. Where that eigenvalue is
// simple, the eigenpair is analytic in K (regular perturbation):
//
//     q = q0 + K q1 + K^2 q2 + ...,      Omega = w1 K + w2 K^2 + w3 K^3 + w4 K^4 + ...,
//
// normalised by q0^H qk = 0 (k >= 1). Collecting powers of K in (L(K) - Omega B) q = 0, order k
// reads
//
//     L0 qk - wk B q0 = -L1 q_{k-1} - L2 q_{k-2} + sum_{j=1}^{k-1} wj B q_{k-j},
//
// one solve per order with the bordered matrix [[L0, -B q0], [q0^H, 0]] (regular exactly where
// 0 is a semisimple eigenvalue). Here one LU serves the null space and every order: the LU of
// M = [[L0, B V], [V^H, 0]], V a fixed generic vector (r of them for r null vectors), gives the
// null space (M [Phi; G] = [0; I]) and, with the r extra solves M [Z; T] = [B Q; 0], every
// solve of the expansion's bordered system (L0 x - B Q y = rhs: y = -T^-1 y~, x = x~ + Z y from
// M [x~; y~] = [rhs; 0]); the normalisation is then V^H qk = 0 instead of q0^H qk = 0 (k >= 1),
// which changes the qk but not the w. Finding r costs one LU per border count tried (from 1
// up) unless null_dimension is passed (e.g. the last call's).
//
// For a real problem (L0, L2 real and L1 imaginary, up to a diagonal similarity), L(-K) =
// conj(L(K)), so Omega(-K) = conj(Omega(K)): w1, w3 imaginary and w2, w4 real,
//
//     Omega = -i c1 K + a2 K^2 - i c3 K^3 + a4 K^4 + ...,
//
// c1 the kinematic wave speed. a2 = 0 is the long-wave neutral condition; the sign of a4 says
// whether the onset there is long-wave. The parts that should vanish are reported
// (parity_defect) rather than assumed. Nothing here knows which problem the pencil comes from.
//
// A null space of dimension r > 1. A discretisation can add null vectors of its own: with the
// granular channel's wall-row variant 0 (continuity kept up to the wall, v = 0 there) the
// continuity rows of the symmetric class outnumber the free v unknowns they act on by two, so
// L0 has two null vectors: the mass mode and a grid-scale (sawtooth) density mode, both with
// Omega(0) = 0 exactly. Then q0 = Q c with Q an orthonormal basis of the null space, and order
// 1 is the r x r problem Y c = w1 c, Y = (P^H B Q)^-1 P^H L1 Q (P the left null space), found
// without P as the bottom block of the bordered solves [[L0, -B Q], [Q^H, 0]] [X; Y] =
// [-L1 Q; 0]. Each eigenvector c of Y starts one branch. Where the w1 are distinct
// (first-order splitting) each branch is regular: the null-space component of q_{k-1} along
// the other branches' directions is fixed by the solvability of order k (the y part of that
// order's bordered solve, expanded in the eigenvectors of Y). The w do not depend on that
// normalisation. With r > 1 the branch is chosen by the largest overlap with q0_guess.
#include <memory>
#include <vector>

#include "neutral/stability/pencil.hpp"

namespace nc {

struct LongWaveExpansion {
  std::vector<cd> w;                // w[0] = 0, w[k] the coefficient of K^k, k = 1..order
  std::vector<Eigen::VectorXcd> q;  // q[0] (unit norm) .. q[order] (q[order] up to a null-space part)
  double c1 = 0;                    // -Im w1: the kinematic wave speed
  double a2 = 0;                    // Re w2: K^2 coefficient of the growth (NaN if order < 2)
  double c3 = 0;                    // -Im w3 (NaN if order < 3)
  double a4 = 0;                    // Re w4 (NaN if order < 4)
  // max over k of |Re wk| / |wk| for odd k and |Im wk| / |wk| for even k: ~ round-off for a
  // problem with L(-K) = conj(L(K)).
  double parity_defect = 0;
  // ||L0 Q||_inf / (||L0||_inf ||Q||_inf), Q the null basis: ~ 1e-16 when L0 is singular.
  double null_residual = 0;
  int null_dimension = 0;       // r: the number of null vectors of L0
  int branch = 0;               // which eigenvector of the order-1 problem (0 .. r-1)
  std::vector<cd> w1_branches;  // w1 of every branch (r values); this branch's is w[1]
  double overlap = 1;           // |q0_guess^H q0| / |q0_guess| (1 with no guess)
  // Pivot ratio min |U_ii| / max |U_ii| of the LU of M (an O(m) singularity indicator; a
  // LAPACK-style rcond estimate would cost more than the LU).
  double pivot_null = 0;
  // The smallest singular value of T, scaled to O(1): near 0, Omega = 0 is not a semisimple
  // eigenvalue (a Jordan block: P^H B Q singular) and the expansion does not exist in this form.
  double semisimple = 0;
};

// How the branch is chosen where L0 has more than one null vector (the mass mode's and, on the
// symmetric class with wall-row variant 0, a grid sawtooth's):
// Overlap: the q0 nearest q0_guess (along a curve, from its last point).
// Neutral: the branch with the smallest |a2|, for a point known to be a long-wave neutral point
// of its branch (a2 = 0 to its tolerance there). Where the two branches' w1 cross (figure 6, N =
// 64, nubar 0.3103: c1 3.5919 and 3.5949) a q0 from two rows back overlaps more with the other
// branch (a2 = -0.045 there), and the row's gradient was that branch's.
enum class LongWaveBranch { Overlap, Neutral };

// The expansion to order `order` (>= 1) of the mode with Omega(0) = 0. q0_guess chooses the
// branch when L0 has more than one null vector: any vector with a clear overlap with the wanted
// q0 (the last q0 along a curve, or the mode's eigenvector at a small K, q0 + O(K)). Throws
// std::runtime_error if L0 has no null vector (null residual above 1e-8), more than 4, a
// semisimple zero whose branches do not split at first order, or r > 1 and no guess.
// null_dimension > 0: L0 has that many null vectors (one LU instead of one per count tried).
LongWaveExpansion long_wave_expansion(const Pencil& P, int order = 4, const Eigen::VectorXcd* q0_guess = nullptr,
                                      int null_dimension = 0, LongWaveBranch choice = LongWaveBranch::Overlap);
// The same expansion, kept with its LU so that its derivatives cost solves, not LUs:
// derivative(dP) is d w_k / ds (k = 0..order, [0] = 0) for the pencil P + s dP at s = 0 (to
// `order` if given and lower: da2 needs order 2), by
// forward-mode differentiation of every step above (null basis, borders, order-1 problem and
// each order's bordered solve) with the one LU of M: about 3 r + order back-substitutions and a
// few products with dL0, dL1, dL2, dB. da2/ds = Re derivative(dP)[2]. dP from
// PencilCache::class_pencil_derivatives (the exact derivative along a base-state tangent).
// Exact up to round-off: no step. The branch is the one chosen at P.
class LongWaveSeries {
 public:
  explicit LongWaveSeries(const Pencil& P, int order = 4, const Eigen::VectorXcd* q0_guess = nullptr, int null_dimension = 0,
                          LongWaveBranch choice = LongWaveBranch::Overlap);
  const LongWaveExpansion& expansion() const { return e_; }
  std::vector<cd> derivative(const Pencil& dP, int order = 0) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
  LongWaveExpansion e_;
};

// Every branch (one per null vector of L0), by increasing |w1|.
std::vector<LongWaveExpansion> long_wave_branches(const Pencil& P, int order = 4, int null_dimension = 0);

// The truncated series sum_k wk K^k, and its real part (the growth, a2 K^2 + a4 K^4 + ...).
cd long_wave_omega(const LongWaveExpansion& e, double K);
double long_wave_growth(const LongWaveExpansion& e, double K);

}  // namespace nc
