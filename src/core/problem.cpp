#include "neutral/core/problem.hpp"

#include <stdexcept>

namespace nc {

std::string ParamInfo::yaml_path() const {
  switch (role) {
    case ParamRole::Material: return "material." + name;
    case ParamRole::State: return "state." + name;
    case ParamRole::Wall: return "wall." + name;
    case ParamRole::BaseUnknown: break;
  }
  return "";
}

int PdeProblem::param_index(const std::string& name) const {
  const auto ps = parameters();
  for (size_t i = 0; i < ps.size(); ++i)
    if (ps[i].name == name) return static_cast<int>(i);
  throw std::logic_error("problem " + this->name() + " has no parameter " + name);
}

}  // namespace nc
