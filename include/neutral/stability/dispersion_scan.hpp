#pragma once
// A dispersion relation sampled as figures 7, 9 and 11 of Wang, Jackson & Sundaresan (1997)
// draw it: the least stable modes of each class at evenly spaced wavenumbers, and the dominant
// mode over them refined in K (refine_dominant) with its error estimates. The dispersion
// scene renders it.
#include <vector>

#include "neutral/stability/stability_point.hpp"

namespace nc {

struct ScanSample {
  double K = 0;
  Symmetry symmetry = Symmetry::Symmetric;
  std::vector<Mode> modes;  // least stable first, at most the scan's n_modes; unconfirmed ones kept, flagged
};

struct DispersionScan {
  std::vector<ScanSample> samples;  // K ascending, each K's classes in symmetry_classes order
  Maximum dominant;
  MaximumErrors errors;
};

// n_K wavenumbers from K_min to K_max (n_K >= 2). Throws std::runtime_error where the dominant
// mode is not bracketed (its growth largest at an end of the range).
DispersionScan scan_dispersion(const PdeProblem& problem, const DispersionRelation& d, double K_min, double K_max,
                               int n_K, int n_modes);

}  // namespace nc
