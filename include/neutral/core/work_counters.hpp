#pragma once
// Counts of the expensive operations, per process: what a run spent its time on, independent
// of the machine's load (benchmarks and summary.json report them beside wall times).
#include <atomic>

namespace nc {

struct WorkCounters {
  std::atomic<long> base_solves{0};      // Newton solves of a base state (warm or cold)
  std::atomic<long> base_jacobians{0};   // AD assemblies of the base Jacobian
  std::atomic<long> linearizations{0};   // AD assemblies of the pencil L0, L1, L2, B
  std::atomic<long> bordered_lus{0};     // LU factorisations of a bordered class pencil
  std::atomic<long> dense_spectra{0};    // QZ (zggev) spectra
  std::atomic<long> shift_inverts{0};    // LU factorisations of A - sigma B for one eigenpair near sigma
  std::atomic<long> sparse_lus{0};       // UMFPACK factorisations of a sparse class pencil A - sigma B
};

WorkCounters& work_counters();

}  // namespace nc
