#include "rayleigh_benard.hpp"

#include "neutral/core/registry.hpp"

namespace nc::rayleigh_benard {
namespace {
const bool registered = register_problem("rayleigh_benard", [] { return std::make_unique<RayleighBenard>(); });
}
}  // namespace nc::rayleigh_benard
