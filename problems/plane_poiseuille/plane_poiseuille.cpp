#include "plane_poiseuille.hpp"

#include "neutral/core/registry.hpp"

namespace nc::poiseuille {
namespace {
const bool registered = register_problem("plane_poiseuille", [] { return std::make_unique<PlanePoiseuille>(); });
}
}  // namespace nc::poiseuille
