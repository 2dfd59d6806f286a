#pragma once
// Problems register themselves under the name a scene's `problem:` key uses, with what they
// show (presentation.hpp).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "neutral/core/presentation.hpp"
#include "neutral/core/problem.hpp"

namespace nc {

using ProblemFactory = std::function<std::unique_ptr<PdeProblem>()>;

// Returns nullptr for an unknown name.
std::unique_ptr<PdeProblem> make_problem(const std::string& name);
std::vector<std::string> problem_names();
bool register_problem(const std::string& name, ProblemFactory factory, Presentation presentation = {});
// The presentation registered under `name`; nullptr for an unknown name.
const Presentation* find_presentation(const std::string& name);

}  // namespace nc
