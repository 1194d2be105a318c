#pragma once
// Runs of occupied frusta along range in one row, the primitives of the posed (motion-
// compensated) index, and their exact bounds in the sweep's own frame (which the Embree index's
// tiles take row by row).
#include <embree3/rtcore.h>

#include <vector>

#include "liraco/occupancy/occupancy_grid.hpp"

namespace liraco {

struct FrustumRun {
  int row = 0;
  int bin_begin = 0;  // first bin
  int bin_end = 0;    // one past the last bin
};

// A run may bridge up to `max_gap_bins` empty bins (the query tests each bin's own weight) and
// is split at `max_run_bins` so its box stays tight.
std::vector<FrustumRun> make_frustum_runs(const OccupancyGrid& grid, int max_run_bins, int max_gap_bins);

// Axis-aligned bounds of the run's annular sector with |z| <= r_max tan(dB_V/2), padded for the
// float rounding of query points.
RTCBounds frustum_run_bounds(const OccupancyGrid& grid, const FrustumRun& run);

}  // namespace liraco
