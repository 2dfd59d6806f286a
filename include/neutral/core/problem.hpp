#pragma once
// The contract between a physical problem (problems/<name>/) and the engine.
//
// A problem is a system of n_fields PDEs in (tau, X, Y) on the channel Y in [-1/2, 1/2],
// written once as a residual templated on the scalar type:
//
//     r_f(q, dq/dtau; p, Y) = 0,   f = 0 .. n_fields-1,
//
// with q a Jet (value and X, Y derivatives to second order) per field, p the parameter
// vector and Y the point (a residual that does not need it omits the argument). Row f belongs
// to field f. At each wall a declared subset of the rows is replaced by
// boundary conditions; the other rows keep the PDE up to the wall.
//
// The steady, X-independent base state solves a subset of the rows (base_rows) for a smaller
// set of base fields, mapped to the full state by base_to_full. Some parameters (for example
// the granular pressure scale A) are unknowns of the base state, each fixed by an integral
// constraint  integral(constraint_integrand(q) dY) = p[target].
//
// The engine differentiates these functions by automatic differentiation (Sacado); a problem
// never writes a Jacobian.
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Sacado.hpp>

#include "neutral/core/jet.hpp"
#include "neutral/core/range.hpp"

namespace nc {

// Forward-mode AD with static storage: derivative arrays live on the stack, no allocation per
// operation (DFad spent half of a Jacobian in malloc). kMaxDirections bounds the directions
// one node seeds (derivative slots per field times fields, plus parameters): 7 per field for a
// linearisation, 28 for the four fields of the problems here. Every Fad carries the whole
// array, used or not: at 64 a jet of them was 3 KB and a linearisation 10% slower.
inline constexpr int kMaxDirections = 32;
using Fad = Sacado::Fad::SLFad<double, kMaxDirections>;
// Second derivatives along a few directions of the base state (its tangents in parameters):
// each value and each derivative of a Fad carries its own derivatives in those directions, so
// the linearisation's coefficients come with their exact derivatives along the tangents
// (linearize_nodes_along). kMaxTangents bounds the directions of one pass.
// Fixed length (SFad): every operation runs over all eight slots, used or not, in loops the
// compiler unrolls and vectorises; the runtime-length SLFad's per-operation length tests made
// the second-order pass of a long-wave gradient row (seven tangents) 2-3 times slower.
inline constexpr int kMaxTangents = 8;
using TangentScalar = Sacado::Fad::SFad<double, kMaxTangents>;
using TangentFad = Sacado::Fad::SLFad<TangentScalar, kMaxDirections>;
// Throws if a problem needs more AD directions per node than Fad holds.
inline void require_directions(int nd, const std::string& what) {
  if (nd > kMaxDirections)
    throw std::length_error(what + " needs " + std::to_string(nd) + " AD directions per node; raise nc::kMaxDirections (" +
                            std::to_string(kMaxDirections) + ") in include/neutral/core/problem.hpp");
}

enum class Parity { Even, Odd };

struct FieldInfo {
  std::string name;
  Parity symmetric_parity;  // parity under Y -> -Y in the symmetric class (S); opposite in A
};

// What a parameter is to the user. Material, state and wall parameters are set in a scene under
// the YAML group of that name (material.e_p, state.nubar, wall.e_w) and may be listed; a
// base-state unknown (granular flow's A) is solved for with the base state, fixed by one of
// base_constraints(), and never set by the user (its default seeds nothing but the vector).
enum class ParamRole { Material, State, Wall, BaseUnknown };

// A parameter of a problem, declared once: its name in the residual's parameter vector (the
// paper's symbol), role, default, admissible range and help line. Scene keys, their
// validation and --keys are made from this list.
struct ParamInfo {
  std::string name;
  ParamRole role;
  double default_value;
  Range range;
  std::string help;

  bool user_set() const { return role != ParamRole::BaseUnknown; }
  // "state.nubar": the group of the role and the name; empty for a base-state unknown.
  std::string yaml_path() const;
};

struct BaseConstraint {
  int unknown_param;  // index of the parameter this constraint determines
  int target_param;   // index of the parameter the integral must equal
};

class PdeProblem {
 public:
  virtual ~PdeProblem() = default;
  virtual std::string name() const = 0;
  virtual std::string citation() const = 0;
  virtual std::vector<FieldInfo> fields() const = 0;
  virtual std::vector<ParamInfo> parameters() const = 0;

  // Whether the problem is symmetric under Y -> -Y (equations, walls and base state). If so the
  // engine splits every spectrum into the classes S and A on the half grid (fields() gives the
  // parities); if not, the spectrum is one class, the whole grid, reported as class S, and
  // fields()' parities are not read.
  virtual bool mirror_symmetric() const { return true; }

  // Interior residual at Y, all rows.
  virtual void interior(const double* p, double Y, const Jet<double>* q, const double* q_t, double* r) const = 0;
  virtual void interior(const Fad* p, double Y, const Jet<Fad>* q, const Fad* q_t, Fad* r) const = 0;
  virtual void interior(const TangentFad* p, double Y, const Jet<TangentFad>* q, const TangentFad* q_t, TangentFad* r) const = 0;
  // Wall residual at side = -1 (Y = -1/2) or +1 (Y = +1/2); rows not in wall_rows() are ignored.
  virtual std::vector<int> wall_rows() const = 0;
  // Where the wall conditions sit in the stability problem. Variant 0 puts the condition of
  // wall row r in row r. A further variant maps wall_rows()[k] to the row given: it keeps a
  // different PDE row at the wall. The physical spectrum does not depend on that choice; a
  // mode that does is spurious (DispersionRelation compares them).
  virtual std::vector<std::vector<int>> wall_row_variants() const { return {wall_rows()}; }
  virtual void wall(int side, const double* p, const Jet<double>* q, double* r) const = 0;
  virtual void wall(int side, const Fad* p, const Jet<Fad>* q, Fad* r) const = 0;
  virtual void wall(int side, const TangentFad* p, const Jet<TangentFad>* q, TangentFad* r) const = 0;

  // Base state.
  virtual std::vector<std::string> base_fields() const = 0;
  virtual std::vector<int> base_rows() const = 0;
  virtual void base_to_full(const double* p, const Jet<double>* b, Jet<double>* q) const = 0;
  virtual void base_to_full(const Fad* p, const Jet<Fad>* b, Jet<Fad>* q) const = 0;
  virtual std::vector<BaseConstraint> base_constraints() const = 0;
  virtual double constraint_integrand(int k, const double* p, const Jet<double>* q) const = 0;
  virtual Fad constraint_integrand(int k, const Fad* p, const Jet<Fad>* q) const = 0;
  // A starting guess for Newton: base fields at Y, and the base unknown parameters written into p.
  virtual void base_guess(double* p, double Y, double* b) const = 0;
  // Named scalar results of a solved base state (e.g. mean velocity, flux); given nodal full
  // fields q[f][i] and quadrature weights.
  virtual std::vector<std::pair<std::string, double>> base_summary(
      const double* p, const std::vector<std::vector<double>>& q, const std::vector<double>& weights) const = 0;
  // Rules joining several parameters (beyond each one's range). Returns the name of the
  // parameter to blame and the rule broken, or an empty name when p is admissible.
  virtual std::pair<std::string, std::string> check_parameters(const double* /*p*/) const { return {}; }

  int n_fields() const { return static_cast<int>(fields().size()); }
  int n_params() const { return static_cast<int>(parameters().size()); }
  int param_index(const std::string& name) const;
};

namespace detail {
// Whether Derived's interior_t takes the point Y: interior_t(p, Y, q, q_t, r).
template <class Derived, class S, class = void>
struct interior_takes_y : std::false_type {};
template <class Derived, class S>
struct interior_takes_y<Derived, S,
                        std::void_t<decltype(std::declval<const Derived&>().interior_t(
                            std::declval<const S*>(), 0.0, std::declval<const Jet<S>*>(), std::declval<const S*>(),
                            std::declval<S*>()))>> : std::true_type {};
}  // namespace detail

// Implements the virtual double/Fad pairs of PdeProblem from one set of member templates in
// Derived: interior_t (with or without Y), wall_t, base_to_full_t, constraint_integrand_t. The
// residual is written once.
template <class Derived>
class ProblemModel : public PdeProblem {
 public:
  void interior(const double* p, double Y, const Jet<double>* q, const double* q_t, double* r) const override { call_interior(p, Y, q, q_t, r); }
  void interior(const Fad* p, double Y, const Jet<Fad>* q, const Fad* q_t, Fad* r) const override { call_interior(p, Y, q, q_t, r); }
  void interior(const TangentFad* p, double Y, const Jet<TangentFad>* q, const TangentFad* q_t, TangentFad* r) const override {
    call_interior(p, Y, q, q_t, r);
  }
  void wall(int side, const double* p, const Jet<double>* q, double* r) const override { self().wall_t(side, p, q, r); }
  void wall(int side, const Fad* p, const Jet<Fad>* q, Fad* r) const override { self().wall_t(side, p, q, r); }
  void wall(int side, const TangentFad* p, const Jet<TangentFad>* q, TangentFad* r) const override { self().wall_t(side, p, q, r); }
  void base_to_full(const double* p, const Jet<double>* b, Jet<double>* q) const override { self().base_to_full_t(p, b, q); }
  void base_to_full(const Fad* p, const Jet<Fad>* b, Jet<Fad>* q) const override { self().base_to_full_t(p, b, q); }
  double constraint_integrand(int k, const double* p, const Jet<double>* q) const override { return self().constraint_integrand_t(k, p, q); }
  Fad constraint_integrand(int k, const Fad* p, const Jet<Fad>* q) const override { return self().constraint_integrand_t(k, p, q); }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
  template <class S>
  void call_interior(const S* p, double Y, const Jet<S>* q, const S* q_t, S* r) const {
    if constexpr (detail::interior_takes_y<Derived, S>::value)
      self().interior_t(p, Y, q, q_t, r);
    else
      self().interior_t(p, q, q_t, r);
  }
};

}  // namespace nc
