#include "neutral/core/registry.hpp"

#include <map>
#include <stdexcept>

namespace nc {
namespace {
struct Entry {
  ProblemFactory factory;
  Presentation presentation;
};
std::map<std::string, Entry>& table() {
  static std::map<std::string, Entry> t;
  return t;
}
}  // namespace

bool register_problem(const std::string& name, ProblemFactory factory, Presentation presentation) {
  table()[name] = {std::move(factory), std::move(presentation)};
  return true;
}

std::unique_ptr<PdeProblem> make_problem(const std::string& name) {
  auto it = table().find(name);
  return it == table().end() ? nullptr : it->second.factory();
}

std::vector<std::string> problem_names() {
  std::vector<std::string> names;
  for (const auto& kv : table()) names.push_back(kv.first);
  return names;
}

const Presentation* find_presentation(const std::string& name) {
  auto it = table().find(name);
  return it == table().end() ? nullptr : &it->second.presentation;
}

const Presentation& presentation_of(const PdeProblem& problem) {
  static const Presentation plain;
  const Presentation* p = find_presentation(problem.name());
  return p ? *p : plain;
}

std::vector<std::pair<std::string, double>> derived_values(const PdeProblem& problem, const double* p) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& d : presentation_of(problem).derived) out.push_back({d.name, 1.0 / p[problem.param_index(d.parameter)]});
  return out;
}

std::vector<int> profile_field_indices(const PdeProblem& problem) {
  const auto fields = problem.fields();
  const auto& names = presentation_of(problem).profile_fields;
  std::vector<int> out;
  if (names.empty())
    for (size_t f = 0; f < fields.size(); ++f) out.push_back(static_cast<int>(f));
  for (const auto& n : names) {
    int k = -1;
    for (size_t f = 0; f < fields.size(); ++f)
      if (fields[f].name == n) k = static_cast<int>(f);
    if (k < 0) throw std::logic_error("problem " + problem.name() + " shows profile field " + n + ", which it does not have");
    out.push_back(k);
  }
  return out;
}

}  // namespace nc
