#include "neutral/core/registry.hpp"

#include <map>

namespace nc {
namespace {
std::map<std::string, ProblemFactory>& table() {
  static std::map<std::string, ProblemFactory> t;
  return t;
}
}  // namespace

bool register_problem(const std::string& name, ProblemFactory factory) {
  table()[name] = std::move(factory);
  return true;
}

std::unique_ptr<PdeProblem> make_problem(const std::string& name) {
  auto it = table().find(name);
  return it == table().end() ? nullptr : it->second();
}

std::vector<std::string> problem_names() {
  std::vector<std::string> names;
  for (const auto& kv : table()) names.push_back(kv.first);
  return names;
}

}  // namespace nc
