#include "neutral/scene/scene.hpp"

#include <algorithm>
#include <sstream>

#include "kinds.hpp"
#include "neutral/stability/dispersion.hpp"
#include "neutral/stability/sparse_dispersion.hpp"
#include "neutral/core/registry.hpp"

namespace nc {

std::string Case::label() const {
  std::ostringstream o;
  for (size_t i = 0; i < varying.size(); ++i) o << (i ? ", " : "") << varying[i].first << " = " << varying[i].second;
  return o.str();
}

Grid GridSpec::make() const {
  return method == Method::Chebyshev ? make_chebyshev_grid(N) : make_fd_grid(N, fd_order);
}

const std::vector<SceneKind>& scene_kinds() {
  static const std::vector<SceneKind> kinds = [] {
    std::vector<SceneKind> k = {base_state_scene(), base_sweep_scene(), dispersion_scene(), eigenfunction_scene(), neutral_curve_scene(), contour_map_scene(), critical_point_scene(), convergence_scene(), sensitivity_scene(), wavenumber_curve_scene()};
    // Why a kind stays below the sparse fd grids: the dense system it still solves there.
    const std::string bordered = "its bordered Newton factors the dense class pencil (O(N^3), 1 GB at N = 2000)";
    for (SceneKind& kind : k) {
      if (kind.name == "base_sweep") kind.dense_only = "LOCA's continuation factors dense base Jacobians (30 s a step at N = 2000)";
      else if (kind.name == "contour_map") kind.dense_only = "its unresolved-mode check reads the full dense spectrum";
      else if (kind.name == "critical_point" || kind.name == "convergence" || kind.name == "wavenumber_curve")
        kind.dense_only = bordered;
      else if (kind.name == "neutral_curve" || kind.name == "sensitivity")
        kind.dense_only = bordered + " and its audits read full dense spectra";
    }
    return k;
  }();
  return kinds;
}

const SceneKind* find_scene_kind(const std::string& name) {
  for (const auto& k : scene_kinds())
    if (k.name == name) return &k;
  return nullptr;
}

std::vector<KeySpec> common_keys(const PdeProblem& problem) {
  std::vector<KeySpec> keys;
  KeySpec scene{"scene", KeyType::String};
  for (const auto& k : scene_kinds()) scene.choices.push_back(k.name);
  scene.help = "the kind of result to compute";
  keys.push_back(scene);
  KeySpec prob{"problem", KeyType::String};
  prob.choices = problem_names();
  prob.default_text = "granular_channel";
  prob.help = "the registered problem to solve";
  keys.push_back(prob);
  for (const auto& p : problem.parameters()) {
    if (!p.user_set()) continue;
    KeySpec k{p.yaml_path(), KeyType::Number};
    k.list_allowed = true;
    static_cast<Range&>(k) = p.range;
    std::ostringstream d;
    d << p.default_value;
    k.default_text = d.str();
    k.help = p.help + "; a list runs each value";
    keys.push_back(k);
  }
  KeySpec method{"discretization.method", KeyType::String};
  method.choices = {"chebyshev", "fd"};
  method.default_text = "chebyshev";
  method.help = "Chebyshev collocation (spectral) or finite differences";
  keys.push_back(method);
  keys.push_back(integer_key("discretization.N", "48", 8, 2000,
                             "number of grid intervals across the channel (even; N+1 nodes). Base states converge over the "
                             "whole range, Chebyshev and fd (Newton stops on the backward error relative to each row's scale, "
                             "since the round-off of D2 grows like N^4). Chebyshev matrices are dense: cost O(N^3) (a base "
                             "state 30 s at N = 2000; a dense QZ spectrum 4 s per K and class at N = 300, with the check grid "
                             "1.5 N), so the stability scenes are practical to N = 500. fd above N = " +
                                 std::to_string(kSparseFrom) +
                                 " goes through sparse matrices (UMFPACK: the base Newton, and spectra by shift-invert from "
                                 "the modes of fd N = " + std::to_string(kShiftN) +
                                 "), cost linear in N, for base_state, dispersion and eigenfunction; the other scenes "
                                 "solve dense bordered or continuation systems and refuse fd N above " +
                                 std::to_string(kSparseFrom)));
  keys.push_back(integer_key("discretization.fd_order", "4", 2, 8, "order of the finite differences (even), method fd only"));
  KeySpec limit = integer_key("limits.max_cases", "1000", 1, 1000000000,
                              "the most cases a scene may ask for (the product of the lengths of its parameter lists, "
                              "times the grid points of a contour_map); counted before any run");
  keys.push_back(limit);
  KeySpec plot{"output.plot", KeyType::Bool};
  plot.default_text = "true";
  plot.help = "draw the result with gnuplot (PNG)";
  keys.push_back(plot);
  return keys;
}

namespace {

SceneInput read_scene_checked(const std::string& path, const std::vector<std::string>& overrides) {
  SceneInput in;
  in.file = load_scene_file(path, overrides);
  const SceneFile& f = in.file;
  // scene and problem first: the rest of the schema depends on them.
  auto scene_node = f.find("scene");
  if (!scene_node) f.fail("", "missing required key 'scene' (one of the kinds listed by neutral_curve --help)");
  if (!scene_node->IsScalar()) f.fail("scene", "'scene' must be the name of a scene kind");
  in.kind = scene_node->Scalar();
  const SceneKind* kind = find_scene_kind(in.kind);
  if (!kind) {
    std::string names;
    std::vector<std::string> list;
    for (const auto& k : scene_kinds()) names += (names.empty() ? "" : ", ") + k.name, list.push_back(k.name);
    const std::string hint = did_you_mean(in.kind, list);
    f.fail("scene", "unknown scene kind '" + in.kind + "'" + (hint.empty() ? " (one of " + names + ")" : hint));
  }
  const auto problem_node = f.find("problem");
  if (problem_node && !problem_node->IsScalar()) f.fail("problem", "'problem' must be the name of a registered problem");
  const std::string problem_name = problem_node ? problem_node->Scalar() : "granular_channel";
  in.problem = make_problem(problem_name);
  if (!in.problem) {
    std::string names;
    for (const auto& n : problem_names()) names += (names.empty() ? "" : ", ") + n;
    const std::string hint = did_you_mean(problem_name, problem_names());
    f.fail("problem", "unknown problem '" + problem_name + "'" + (hint.empty() ? " (one of " + names + ")" : hint));
  }
  if (kind->not_applicable) {
    const std::string why = kind->not_applicable(*in.problem);
    if (!why.empty()) f.fail("scene", "scene kind " + kind->name + " does not apply to problem " + problem_name + ": " + why);
  }
  std::vector<KeySpec> schema = common_keys(*in.problem);
  for (auto& k : kind->keys(*in.problem)) schema.push_back(k);
  in.file.schema = schema;
  validate(f, schema);

  in.grid.method = f.string("discretization.method") == "fd" ? Method::FiniteDifference : Method::Chebyshev;
  in.grid.N = f.integer("discretization.N");
  in.grid.fd_order = f.integer("discretization.fd_order");
  if (in.grid.N % 2) f.fail("discretization.N", "'discretization.N' must be even (a node on the centreline, symmetric grids)");
  if (in.grid.fd_order % 2) f.fail("discretization.fd_order", "'discretization.fd_order' must be even");
  if (in.grid.method == Method::FiniteDifference && in.grid.N < in.grid.fd_order + 2)
    f.fail("discretization.N", "'discretization.N' must be at least fd_order + 2 for finite differences");
  if (in.grid.method == Method::FiniteDifference && in.grid.N > kSparseFrom && !kind->dense_only.empty())
    f.fail("discretization.N", "scene kind " + kind->name + " takes fd N up to " + std::to_string(kSparseFrom) + ": " +
                                   kind->dense_only + " (base_state, dispersion and eigenfunction take fd N to 2000)");
  in.plot = f.boolean("output.plot");

  // The work bound, counted before any case is built.
  const auto params = in.problem->parameters();
  double count = 1;
  std::string lists, first_list;
  for (const auto& info : params) {
    if (!info.user_set()) continue;
    const auto node = f.find(info.yaml_path());
    if (node && node->IsSequence() && node->size() > 1) {
      count *= static_cast<double>(node->size());
      lists += (lists.empty() ? "" : " x ") + std::to_string(node->size()) + " (" + info.yaml_path() + ")";
      if (first_list.empty()) first_list = info.yaml_path();
    }
  }
  const double points = kind->points_per_case ? kind->points_per_case(f) : 1;
  const double work = count * points;
  const int limit = f.integer("limits.max_cases");
  if (work > limit) {
    std::ostringstream o;
    o.precision(15);
    o << "the scene asks for " << work << " cases (";
    if (!lists.empty()) o << "parameter lists " << lists;
    if (points != 1) o << (lists.empty() ? "" : ", ") << (lists.empty() ? "" : "each ") << "a grid of " << points << " points";
    o << "), more than limits.max_cases = " << limit << "; raise limits.max_cases to run them";
    f.fail(first_list.empty() ? std::string("limits.max_cases") : first_list, o.str());
  }

  // Cases: the Cartesian product of every parameter given as a list.
  std::vector<double> base(params.size());
  std::vector<std::pair<int, std::vector<double>>> plists;
  for (size_t k = 0; k < params.size(); ++k) {
    base[k] = params[k].default_value;
    if (!params[k].user_set()) continue;
    const auto values = f.numbers(params[k].yaml_path(), {params[k].default_value});
    base[k] = values.front();
    if (values.size() > 1) {
      plists.push_back({static_cast<int>(k), values});
      in.varying_names.push_back(params[k].name);
    }
  }
  in.cases.push_back({base, {}});
  for (const auto& [k, values] : plists) {
    std::vector<Case> next;
    for (const auto& c : in.cases)
      for (double v : values) {
        Case d = c;
        d.p[k] = v;
        d.varying.push_back({params[k].name, v});
        next.push_back(d);
      }
    in.cases = next;
  }
  for (const auto& c : in.cases) {
    const auto [name, rule] = in.problem->check_parameters(c.p.data());
    if (!name.empty()) {
      std::string yaml_path = name;
      for (const auto& p : params)
        if (p.name == name) yaml_path = p.yaml_path();
      f.fail(yaml_path, "'" + yaml_path + "' breaks the rule " + rule + (c.varying.empty() ? "" : " at " + c.label()));
    }
  }
  if (kind->check) kind->check(in);
  return in;
}

}  // namespace

SceneInput read_scene(const std::string& path, const std::vector<std::string>& overrides) {
  // Whatever a check throws (a yaml-cpp conversion, a parameter a problem lacks) is bad input.
  try {
    return read_scene_checked(path, overrides);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw ConfigError(path + ": error: " + e.what());
  }
}

KeySpec parameter_key(const PdeProblem& problem, const std::string& path, const std::string& default_text,
                      const std::string& help) {
  KeySpec k{path, KeyType::String};
  for (const auto& p : problem.parameters())
    if (p.user_set()) k.choices.push_back(p.name);
  k.choice_noun = "a parameter of problem " + problem.name();
  // A default the problem lacks (granular flow's nubar for plane Poiseuille) makes the key required.
  if (std::find(k.choices.begin(), k.choices.end(), default_text) != k.choices.end()) k.default_text = default_text;
  k.help = help;
  return k;
}

KeySpec symmetry_key(const PdeProblem& problem, const std::string& path, const std::string& help) {
  KeySpec k{path, KeyType::String};
  for (Symmetry s : symmetry_classes(problem)) k.choices.push_back(std::string(1, symmetry_code(s)));
  k.choices.push_back("either");
  if (!problem.mirror_symmetric()) k.choice_noun = "a class of problem " + problem.name() + " (no Y -> -Y symmetry: one class)";
  k.default_text = "either";
  k.help = help;
  return k;
}

void check_parameter_key(const SceneInput& in, const std::string& key) {
  const std::string name = in.file.string(key);
  for (const auto& p : in.problem->parameters())
    if (p.name == name && p.user_set()) return;
  std::vector<std::string> names;
  std::string list;
  for (const auto& p : in.problem->parameters())
    if (p.user_set()) names.push_back(p.name), list += (list.empty() ? "" : ", ") + p.name;
  in.file.fail(key, "'" + key + "' = " + name + " is not a parameter of problem " + in.problem->name() + " (one of " + list + ")");
}

std::string needs_parameters(const PdeProblem& problem, int n, const std::string& what) {
  std::vector<std::string> names;
  for (const auto& p : problem.parameters())
    if (p.user_set()) names.push_back(p.name);
  if (static_cast<int>(names.size()) >= n) return "";
  std::string list;
  for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
  return what + " needs " + std::to_string(n) + " parameters and the problem has " + std::to_string(names.size()) +
         (names.empty() ? "" : " (" + list + ")");
}

KeySpec tolerance_key() {
  KeySpec k{"discretization.tolerance", KeyType::Number};
  k.min = 0;
  k.max = 1;
  k.default_text = "0";
  k.help = "relative accuracy asked of every reported number: N is raised from discretization.N by factors of 1.5 "
           "until the largest error estimate meets it, to N = 1000 for base_state and base_sweep (fd base_sweep to " +
           std::to_string(kSparseFrom) + ", its dense continuation), 300 for dispersion "
           "(2000 for fd, the sparse path) and critical_point and wavenumber_curve (each curve traced again at the raised N), "
           "192 for the traced curves of neutral_curve and sensitivity (each traced again at the raised N) "
           "(cost; exit 1 naming the N and error reached if that cannot, at once when the round-off floor of finer grids, "
           "1e-15 N^2 or more, is above the tolerance); "
           "0: the scene's N, its error estimates reported";
  return k;
}

double read_tolerance(const SceneInput& in) { return in.file.number("discretization.tolerance"); }

namespace {
// Every estimate of every scene is at least the round-off floor of its grid, 1e-15 N^2 or more
// (base_state_floor, eigenvalue_floor): no grid whose floor lies above the tolerance can meet it.
bool floor_above(double tolerance, int N) { return tolerance > 0 && 1e-15 * N * static_cast<double>(N) > tolerance; }
}  // namespace

std::vector<int> tolerance_ladder(int N, int cap, double tolerance) {
  std::vector<int> out = {N};
  while (out.back() < cap) {
    const int next = std::min(cap, check_resolution(out.back()));
    if (floor_above(tolerance, next)) break;
    out.push_back(next);
  }
  return out;
}

std::string tolerance_not_met(const SceneInput& in, const std::string& where, double reached, int N,
                              const std::string& what) {
  std::ostringstream o;
  o.precision(2);
  o << "discretization.tolerance = " << read_tolerance(in) << " not met" << (where.empty() ? "" : " at " + where)
    << ": the largest error estimate (" << what << ") is " << reached << " at discretization.N = " << N
    << ", the largest N tried";
  if (floor_above(read_tolerance(in), check_resolution(N)))
    o << " (a finer grid's round-off floor, 1e-15 N^2 relative or more, is above the tolerance)";
  return o.str();
}

std::string describe_schema(const std::string& problem_name) {
  std::ostringstream o;
  const auto problem = make_problem(problem_name);
  if (!problem) {
    std::string names;
    for (const auto& n : problem_names()) names += (names.empty() ? "" : ", ") + n;
    throw ConfigError("--problem " + problem_name + ": error: unknown problem" + did_you_mean(problem_name, problem_names()) +
                      " (one of " + names + ")");
  }
  o << "Keys of every scene (problem " << problem_name << "):\n";
  for (const auto& k : common_keys(*problem))
    o << "  " << k.path << " = " << (k.default_text.empty() ? "(required)" : k.default_text) << "  [" << k.rule()
      << "]  " << k.help << "\n";
  for (const auto& kind : scene_kinds()) {
    o << "\nscene: " << kind.name << " - " << kind.summary << "\n";
    const std::string why = kind.not_applicable ? kind.not_applicable(*problem) : "";
    if (!why.empty()) {
      o << "  does not apply to problem " << problem_name << ": " << why << "\n";
      continue;
    }
    for (const auto& k : kind.keys(*problem))
      o << "  " << k.path << " = " << (k.default_text.empty() ? "(required)" : k.default_text) << "  [" << k.rule()
        << "]  " << k.help << "\n";
  }
  return o.str();
}

}  // namespace nc
