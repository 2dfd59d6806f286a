#include "neutral/core/range.hpp"

#include <sstream>

namespace nc {

std::string Range::describe(const std::string& name) const {
  std::ostringstream o;
  const bool lo = std::isfinite(min), hi = std::isfinite(max);
  if (lo && hi)
    o << min << (min_inclusive ? " <= " : " < ") << name << (max_inclusive ? " <= " : " < ") << max;
  else if (lo)
    o << name << (min_inclusive ? " >= " : " > ") << min;
  else if (hi)
    o << name << (max_inclusive ? " <= " : " < ") << max;
  return o.str();
}

}  // namespace nc
