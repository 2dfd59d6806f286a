#include "rayleigh_benard.hpp"

#include "neutral/core/registry.hpp"

namespace nc::rayleigh_benard {
namespace {
Presentation presentation() {
  Presentation s;
  s.wavenumber = "k";
  s.speed = "c";
  s.profile_fields = {"T"};
  s.sweep_columns = {"Ra"};
  s.eigenfunction_field = "w";
  s.map_x = "k";
  s.map_y = "Ra";
  return s;
}
const bool registered =
    register_problem("rayleigh_benard", [] { return std::make_unique<RayleighBenard>(); }, presentation());
}
}  // namespace nc::rayleigh_benard
