#pragma once
// The scene kinds the tool offers, one file each.
#include "neutral/scene/scene.hpp"

namespace nc {
SceneKind base_state_scene();
SceneKind base_sweep_scene();
SceneKind dispersion_scene();
SceneKind eigenfunction_scene();
SceneKind neutral_curve_scene();
SceneKind contour_map_scene();
SceneKind critical_point_scene();
SceneKind convergence_scene();
}  // namespace nc
