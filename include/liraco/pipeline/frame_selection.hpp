#pragma once
// Choosing a long log's most informative frames (DatasetOptions::select_frames): each sweep
// scored by the structure around the radar (occupancy/sweep_structure.hpp) under the cost's own
// occupancy thresholds.
#include <functional>

#include "liraco/data/radar_sweep.hpp"
#include "liraco/occupancy/occupancy_options.hpp"

namespace liraco {

// Validates the options (throws std::invalid_argument naming the bad one). A sweep with nothing
// left after cropping scores 0 (it is reported if it is chosen and prepared).
std::function<double(const RadarSweep&, double radar_min_range_m)> structure_frame_score(const OccupancyOptions& occupancy);

}  // namespace liraco
