#pragma once
// The process's allocator, set for this tool's working set: many short-lived matrices of
// 100-300 KB (class pencils, bordered matrices, their LUs) per neutral point.

namespace nc {

// glibc serves blocks above its mmap threshold (128 KB at first) by mmap and returns the top
// of the heap to the system once 128 KB are free: each such matrix then costs fresh pages,
// zeroed by the kernel on first touch. Measured on the bordered Newton (CriticalPoint/1, N = 48):
// a third of its time in page faults. Keeping freed memory in the heap (mmap above 16 MB only,
// trim above 128 MB) removes them; peak memory is what the largest point needs either way.
// Call once at the start of main(), before any thread starts.
void keep_freed_memory();

}  // namespace nc
