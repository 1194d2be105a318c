#pragma once
// Coarser copies of prepared frames for coarse-to-fine search: radar cells merged f x f (rows x
// bins) keeping the largest weight, LiDAR points subsampled by a stride. The merged grid is a
// regular polar grid of its own (spacing and beam width f times the original), so the polar
// index serves it exactly.
#include <vector>

#include "liraco/cost/prepared_frame.hpp"

namespace liraco {

// Throws std::invalid_argument when the rows are not divisible by the factor.
OccupancyGrid coarsen_grid(const OccupancyGrid& grid, int factor);
std::vector<PreparedFrame> coarsen_frames(const std::vector<PreparedFrame>& frames, int factor, int point_stride);

}  // namespace liraco
