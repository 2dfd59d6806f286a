#pragma once
// A scene asks for one kind of result. Each kind declares the keys it adds to the common
// schema and computes only what its output needs.
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "neutral/core/presentation.hpp"
#include "neutral/core/problem.hpp"
#include "neutral/discretization/grid.hpp"
#include "neutral/scene/config.hpp"
#include "neutral/scene/output.hpp"

namespace nc {

// One parameter point of a scene: the full parameter vector, and the parameters that were
// given as lists (so differ between cases) with their values here.
struct Case {
  std::vector<double> p;
  std::vector<std::pair<std::string, double>> varying;
  std::string label() const;  // "e_w = 0.5"
};

struct GridSpec {
  Method method = Method::Chebyshev;
  int N = 48;
  int fd_order = 4;
  Grid make() const;
};

struct SceneInput {
  SceneFile file;
  std::string kind;
  std::unique_ptr<PdeProblem> problem;
  std::vector<Case> cases;       // the Cartesian product of every listed parameter
  std::vector<std::string> varying_names;
  GridSpec grid;
  bool plot = true;
};

struct SceneKind {
  std::string name;
  std::string summary;                      // one line for --help
  // Keys beyond the common ones; a key that names a parameter takes its choices from the problem.
  std::function<std::vector<KeySpec>(const PdeProblem&)> keys;
  // Checks beyond the schema (cross-key rules); throws ConfigError via file.fail.
  std::function<void(const SceneInput&)> check;
  // Computes and writes; returns the process exit status. Throws SolveError on a failed solve.
  std::function<int(const SceneInput&, const OutputDir&, std::ostream&)> run;
  // Optional: parameter points each case computes (a contour map's grid), for the work bound;
  // read from the validated file. Null: one.
  std::function<double(const SceneFile&)> points_per_case = nullptr;
  // Optional: why the kind does not apply to a problem (a neutral curve of a problem with one
  // parameter), or empty where it does. Null: it applies to every problem.
  std::function<std::string(const PdeProblem&)> not_applicable = nullptr;
  // True if run() computes its cases through run_cases (parallel_cases.hpp): under mpirun the
  // other ranks then run it too, to serve them; otherwise they leave at once.
  bool spreads_cases = false;
  // Empty: the kind runs on fd grids above kSparseFrom (grid.hpp) through the sparse path.
  // Otherwise why it does not (a dense system it still solves), and read_scene refuses such N.
  std::string dense_only = {};
};

const std::vector<SceneKind>& scene_kinds();
const SceneKind* find_scene_kind(const std::string& name);

// Keys every scene has: scene, problem, the problem's parameters, discretization, output.
std::vector<KeySpec> common_keys(const PdeProblem& problem);

// Reads, validates and expands a scene file; throws ConfigError naming file:line:col (or the
// --set argument), never anything else. The number of cases (the product of the parameter
// lists, times points_per_case) is counted before they are built and refused above
// limits.max_cases.
SceneInput read_scene(const std::string& path, const std::vector<std::string>& overrides);

// The annotated schema of every scene kind for one registered problem (--keys [--problem NAME]);
// throws ConfigError for an unknown problem.
std::string describe_schema(const std::string& problem_name);

}  // namespace nc
