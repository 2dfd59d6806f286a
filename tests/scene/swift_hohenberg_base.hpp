#pragma once
// What the test problems of tests/scene share: a Swift-Hohenberg operator in X written second
// order as two fields, u and w = u_XX + 4 u (an algebraic row, as continuity is in plane
// Poiseuille flow), u = w = 0 at both walls, and a base state of u alone (X-independent, so
// w = 4 u). Each problem adds its parameters and its row for u (interior_t).
#include <string>
#include <utility>
#include <vector>

#include "neutral/core/presentation.hpp"
#include "neutral/core/problem.hpp"

namespace nc::testing {

template <class Derived>
class SwiftHohenbergBase : public ProblemModel<Derived> {
 public:
  std::vector<FieldInfo> fields() const override { return {{"u", Parity::Even}, {"w", Parity::Even}}; }
  std::vector<int> wall_rows() const override { return {0, 1}; }
  std::vector<std::string> base_fields() const override { return {"u"}; }
  std::vector<int> base_rows() const override { return {0}; }
  std::vector<BaseConstraint> base_constraints() const override { return {}; }
  void base_guess(double*, double, double* b) const override { b[0] = 0; }
  template <class S>
  void wall_t(int, const S*, const Jet<S>* q, S* r) const {
    r[0] = q[0].v;
    r[1] = q[1].v;
  }
  template <class S>
  void base_to_full_t(const S*, const Jet<S>* b, Jet<S>* q) const {
    q[0] = b[0];
    q[1] = 4.0 * b[0];
  }
  template <class S>
  S constraint_integrand_t(int, const S*, const Jet<S>*) const { return S(0); }

 protected:
  // The row of w: w - (u_XX + 4 u).
  template <class S>
  static S w_row(const Jet<S>* q) { return (q[1] - (dX(dX(q[0])) + 4.0 * q[0])).v; }
};

// What they show: profiles of u, sweep tables of `sweep_columns`, boundaries in (D, r), contour
// maps in (K, r).
inline Presentation swift_hohenberg_presentation(std::vector<std::string> sweep_columns) {
  Presentation s;
  s.profile_fields = {"u"};
  s.sweep_columns = std::move(sweep_columns);
  s.along = "D";
  s.solve_for = "r";
  s.map_x = "K";
  s.map_y = "r";
  return s;
}

}  // namespace nc::testing
