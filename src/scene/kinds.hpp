#pragma once
// The scene kinds the tool offers, one file each.
#include <nlohmann/json.hpp>

#include "neutral/neutral/neutral_curve.hpp"
#include "neutral/neutral/neutral_errors.hpp"
#include "neutral/neutral/neutral_system.hpp"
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
SceneKind wavenumber_curve_scene();
SceneKind sensitivity_scene();

// discretization.tolerance (issue 10, item 2), for the scenes that choose their own N: 0 (the
// default) keeps the scene's N and reports its error estimates; a relative tolerance > 0 raises
// N along tolerance_ladder until the largest estimate meets it.
KeySpec tolerance_key();
double read_tolerance(const SceneInput& in);
// The scene's N, then 1.5 N (even, as the check grid) repeatedly, up to cap: 1000 for base
// states (its check grid 1500: 12 s), 300 for spectra (dense QZ: about 4 s per K and class).
// N, then N raised by factors of 1.5 to cap; without the rungs whose round-off floor is already
// above `tolerance` (such a grid cannot meet it).
std::vector<int> tolerance_ladder(int N, int cap, double tolerance);
// The exit-1 message when the ladder ends without meeting the tolerance.
std::string tolerance_not_met(const SceneInput& in, const std::string& where, double reached, int N, const std::string& what);

// A key whose value names a parameter of `problem`: its choices are the problem's user-set
// parameters. An empty default_text, or one that is not among them, makes it required.
KeySpec parameter_key(const PdeProblem& problem, const std::string& path, const std::string& default_text,
                      const std::string& help);
// Refuses `key` (its value, or its declared default) unless it names a parameter of the
// scene's problem.
void check_parameter_key(const SceneInput& in, const std::string& key);

// A key choosing a symmetry class: the problem's classes (S and A, or S alone without the
// Y -> -Y symmetry) and "either", its default.
KeySpec symmetry_key(const PdeProblem& problem, const std::string& path, const std::string& help);

// For SceneKind::not_applicable: empty if `problem` has at least n user-set parameters, else
// "<what> needs n parameters and the problem has m (a, b)".
std::string needs_parameters(const PdeProblem& problem, int n, const std::string& what);

// The `neutral:` keys shared by the boundary-tracing scenes, and the options they set.
std::vector<KeySpec> neutral_trace_keys(const PdeProblem& problem);
TraceOptions read_trace_options(const SceneInput& in);
// Their cross-key rules: along and solve_for parameters of the problem, and distinct.
void check_trace_keys(const SceneInput& in);

// critical.json of a critical point: mu, K and the speed under the problem's own names (Re,
// alpha, c), the frequency, class, N, Newton residuals and the other parameters.
nlohmann::json critical_point_json(const PdeProblem& problem, const Grid& grid, const NeutralPoint& np, int mu);
// Its error estimates (neutral_errors.hpp) as <mu>_error, <K>_error, <speed>_error,
// frequency_error, error (the largest) and N_check.
void add_point_errors(nlohmann::json& j, const PdeProblem& problem, const PointErrors& e, int mu);
}  // namespace nc
