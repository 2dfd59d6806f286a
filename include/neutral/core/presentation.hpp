#pragma once
// What a problem shows, apart from its physics: the names its literature gives the wavenumber
// and the phase speed, the fields of profile files, the columns of sweep tables, quantities
// derived from its parameters, and the parameters scenes use when the file names none. A
// problem registers it with its factory (registry.hpp); the residual contract (problem.hpp)
// knows nothing of it. Every name here is an output or key name other programs read: changing
// one changes a file's header.
#include <string>
#include <utility>
#include <vector>

namespace nc {

class PdeProblem;

// A column 1 / parameter (granular flow's d/Delta = 1/width, the ordinate of figure 6): the
// only kind of derived quantity a problem has needed. A contour map may take it as an axis.
struct DerivedColumn {
  std::string name;
  std::string parameter;
  std::string help;
};

struct Presentation {
  std::string wavenumber = "K";             // plane Poiseuille: alpha
  std::string speed = "speed";              // -Im(Omega)/K; plane Poiseuille: c
  std::vector<std::string> profile_fields;  // fields of base-state profiles; empty: every field
  std::vector<std::string> sweep_columns;   // parameter or base_summary names of sweep tables
  std::vector<std::string> sweep_plot;      // those drawn, a panel each; empty: the summary values
  std::vector<DerivedColumn> derived;       // after the parameters in tables of boundary points
  std::string eigenfunction_field;          // eigenfunction scenes' default field; empty: the first
  // Defaults of the keys that name parameters: the plane of boundary scenes (neutral.along,
  // neutral.solve_for; along is also sweep.parameter's) and a contour map's axes (a parameter,
  // a derived column or the wavenumber). Empty: the key is required.
  std::string along, solve_for;
  std::string map_x, map_y;
};

// The presentation `problem` registered under its name, or the default one.
const Presentation& presentation_of(const PdeProblem& problem);
// The derived columns' values at the parameter vector p, in declared order.
std::vector<std::pair<std::string, double>> derived_values(const PdeProblem& problem, const double* p);
// Indices of the profile fields.
std::vector<int> profile_field_indices(const PdeProblem& problem);

}  // namespace nc
