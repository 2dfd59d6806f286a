// The long-wave variant's effect on the traced A -> long-wave switch (docs/validation.md, "The
// second null vector of L0"): the same trace with the long-wave expansion on wall-row variant 0
// (main before the fix) and on variant 1 (the problem's long_wave_variant()), on Chebyshev N
// given on the command line. Usage: long_wave_variant_convergence CASE N...
//   CASE fig6: e_w 0.5, e_p 0.95, nubar 0.295 -> 0.31 (TracerRobustness.ErrorEstimateAtASteepLongWaveSwitchRow)
//   CASE ew1:  e_w 1, e_p 0.93, nubar 0.29 -> 0.307 (TracerRobustness.LongWaveBranchAtTheElasticWallStops...)
//   CASE window: e_w 0.5, e_p 0.95, nubar 0.27 -> 0.33, width 8-60 (the sensitivity scene's window)
// or, for the expansion at one point: long_wave_variant_convergence a2 NUBAR WIDTH E_W E_P N...
// (every branch of L0's symmetric null space on variant 0, the mass mode on variant 1).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "base_fixture.hpp"
#include "neutral/neutral/neutral_curve.hpp"
#include "neutral/stability/long_wave.hpp"
#include "neutral/stability/pencil_cache.hpp"
#include "neutral/stability/spectrum.hpp"

using namespace nc;
using namespace nc::granular;

namespace {
struct Variant0 : GranularChannel {
  int long_wave_variant() const override { return 0; }
};
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return 2;
  const std::string which = argv[1];
  const GranularChannel v1;
  const Variant0 v0;
  if (which == "dense") {
    // The expansion to order 6 against the dense eigenvalue nearest it at small K, both variants.
    auto p = nc::testing::granular_params(std::atof(argv[2]), std::atof(argv[3]), std::atof(argv[4]));
    p[kEp] = std::atof(argv[5]);
    for (int a = 6; a < argc; ++a) {
      const int N = std::atoi(argv[a]);
      PencilCache cache(v1, make_chebyshev_grid(N));
      for (int v = 0; v < 2; ++v) {
        const Pencil& P = v ? cache.long_wave_pencil(p).pencil : cache.class_pencil(p, Symmetry::Symmetric).pencil;
        for (const auto& e : long_wave_branches(P, 6)) {
          if (e.c1 < 6) continue;  // the mass mode's branch
          std::printf("dense N %d variant %d: c1 %.10f a2 %.6e a4 %.6e a6 %.6e\n", N, v, e.c1, e.a2, e.a4, e.w[6].real());
          for (double K : {2.5e-4, 5e-4, 1e-3, 2e-3, 4e-3}) {
            cd series = 0;
            for (int k = 1; k <= 6; ++k) series += e.w[k] * std::pow(K, k);
            const auto raw = generalized_eigen(P.L(K), P.B.cast<cd>(), false, false);
            cd best = HUGE_VAL;
            for (const auto& x : raw)
              if (std::abs(x.omega - series) < std::abs(best - series)) best = x.omega;
            Eigenpair near;
            const bool ok = eigenpair_near(P.L(K), P.B.cast<cd>(), best, near, 1e-14, 30);
            std::printf("   K %.1e: QZ Re/K^2 %.8e, shift-invert from it %.8e (%d), series Re/K^2 %.8e\n", K, best.real() / (K * K),
                        near.omega.real() / (K * K), int(ok), series.real() / (K * K));
          }
        }
      }
    }
    return 0;
  }
  if (which == "a2") {
    auto p = nc::testing::granular_params(std::atof(argv[2]), std::atof(argv[3]), std::atof(argv[4]));
    p[kEp] = std::atof(argv[5]);
    for (int a = 6; a < argc; ++a) {
      const int N = std::atoi(argv[a]);
      PencilCache cache(v1, make_chebyshev_grid(N));
      for (int v = 0; v < 2; ++v) {
        const Pencil& P = v ? cache.long_wave_pencil(p).pencil : cache.class_pencil(p, Symmetry::Symmetric).pencil;
        for (const auto& e : long_wave_branches(P, 4))
          std::printf("a2 N %d variant %d branch %d/%d: c1 %.10f a2 %.10f a4 %.6g\n", N, v, e.branch, e.null_dimension, e.c1, e.a2, e.a4);
      }
      std::fflush(stdout);
    }
    return 0;
  }
  for (int a = 2; a < argc; ++a) {
    const int N = std::atoi(argv[a]);
    const Grid g = make_chebyshev_grid(N);
    double from = 0.295, to = 0.31, e_w = 0.5, e_p = 0.95, start = 33.3;
    if (which == "ew1") from = 0.29, to = 0.307, e_w = 1.0, e_p = 0.93;
    if (which == "window") from = 0.27, to = 0.33;
    const TraceOptions o = nc::testing::nubar_trace(from, to, 8, 60, which == "window" ? 0.05 : 0.1, 0.02, 40);
    auto p = nc::testing::granular_params(from, start, e_w);
    p[kEp] = e_p;
    for (int v = 0; v < 2; ++v) {
      const PdeProblem& problem = v ? static_cast<const PdeProblem&>(v1) : static_cast<const PdeProblem&>(v0);
      const NeutralCurve c = trace_neutral_curve(problem, g, p, o);
      std::printf("%s N %d variant %d: complete %d, %zu rows, last nubar %.6f", which.c_str(), N, v, int(c.complete),
                  c.points.size(), c.points.empty() ? NAN : c.points.back().along);
      for (const auto& s : c.switches)
        std::printf("; switch %c%s -> %s at %.10f / %.10f", symmetry_code(s.from_symmetry), s.long_wave_from ? "(LW)" : "",
                    s.long_wave_to ? "LW" : (s.to_symmetry == Symmetry::Symmetric ? "S" : "A"), s.along, s.mu);
      std::printf("\n   message: %s\n", c.message.c_str());
      std::fflush(stdout);
    }
  }
}
