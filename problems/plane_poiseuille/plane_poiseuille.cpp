#include "plane_poiseuille.hpp"

#include "neutral/core/registry.hpp"

namespace nc::poiseuille {
namespace {
Presentation presentation() {
  Presentation s;
  s.wavenumber = "alpha";
  s.speed = "c";
  s.profile_fields = {"u"};
  s.sweep_columns = {"Re", "ubar"};
  s.map_x = "alpha";  // the plane of the neutral curve figure (Orszag 1971)
  s.map_y = "Re";
  return s;
}
const bool registered =
    register_problem("plane_poiseuille", [] { return std::make_unique<PlanePoiseuille>(); }, presentation());
}
}  // namespace nc::poiseuille
