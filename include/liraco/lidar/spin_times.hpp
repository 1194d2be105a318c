#pragma once
// Per-point firing times of a spinning LiDAR whose file has none (ORR's velodyne .bin),
// estimated from each point's azimuth.
//
// The points are stored in firing order within each ring, every ring covering one turn from
// the same start azimuth (checked on the ORR sample: every ring starts at ~93.7 deg and ends
// at ~92.6 deg). So the first points' azimuths mark the start of the spin (the first one that
// agrees with those after it: one stray or zero point does not move every point's time), the
// sign of most consecutive azimuth steps gives its direction, and a point's share of the turn
// past the start is its share of the spin period.
#include <string>
#include <vector>

#include "liraco/data/lidar_scan.hpp"

namespace liraco {

// Where the file's time stamp lies within the spin.
enum class SpinStamp { kStart, kMiddle, kEnd };
SpinStamp spin_stamp_from_name(const std::string& name);  // throws std::invalid_argument
const char* spin_stamp_name(SpinStamp stamp);

// Times [s] relative to the scan's stamp, one per point; empty for an empty scan.
std::vector<float> estimate_spin_times_s(const LidarScan& scan, double spin_rate_hz, SpinStamp stamp);

}  // namespace liraco
