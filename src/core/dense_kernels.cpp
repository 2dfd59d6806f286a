// OpenBLAS's own threads off: the tool already runs LAPACK from its own threads (an audit's two
// classes, a curve's strands, a family's cases), and OpenBLAS's threads beside them spun for the
// cores: a factorisation of n = 133 took 40-57 ms instead of 0.6 (docs/performance.md, session 9).
// Set before main, so that no LAPACK call of any library runs with more.
extern "C" void openblas_set_num_threads(int);

namespace {
[[maybe_unused]] const bool kOneOpenBlasThread = (openblas_set_num_threads(1), true);
}  // namespace
