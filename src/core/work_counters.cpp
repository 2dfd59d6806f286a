#include "neutral/core/work_counters.hpp"

namespace nc {

WorkCounters& work_counters() {
  static WorkCounters c;
  return c;
}

}  // namespace nc
