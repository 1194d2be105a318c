#pragma once
// How much a sweep can tell the extrinsic, from its occupancy alone (the LiDAR's view needs the
// extrinsic being sought): structure all around the radar constrains yaw and translation in every
// direction, and its far cells the tilts. Scores frames for selection in long logs.
#include "liraco/occupancy/occupancy_grid.hpp"

namespace liraco {

constexpr int kStructureSectors = 16;

// Sum over kStructureSectors equal azimuth sectors of log(1 + W_s), W_s the occupied cells'
// weight in the sector: diminishing returns within a sector, so a sweep with structure in every
// direction outscores one with a single long wall.
double sweep_structure_score(const OccupancyGrid& grid);

}  // namespace liraco
