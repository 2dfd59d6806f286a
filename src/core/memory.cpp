#include "neutral/core/memory.hpp"

#include <malloc.h>

namespace nc {

void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 16 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
}

}  // namespace nc
