#pragma once
// Per-point weights that undo the LiDAR's non-uniform vertical sampling: each point weighs its
// ring's elevation spacing (over the mean spacing), so a sum over points approximates an
// integral over elevation and dense rings (an Alpha-Prime's, near its horizon) no longer pull
// the plain count towards putting them into the radar band.
#include <vector>

#include "liraco/data/lidar_scan.hpp"

namespace liraco {

// Ring elevations come from the ring field where the scan has one, else from clustering the
// elevations of points farther than 5 m (gaps over 0.25 deg separate rings). Weights are 1
// when fewer than 3 rings are found.
std::vector<float> beam_density_weights(const LidarScan& scan);

}  // namespace liraco
