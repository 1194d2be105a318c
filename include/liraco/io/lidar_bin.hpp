#pragma once
// LiDAR .bin layouts (all float32, little-endian):
//   kOrrPlanar     ORR velodyne: all x, then all y, then all z, then all intensity
//   kBoreas6       Boreas: interleaved x y z intensity ring t (t [s] relative to the file time)
//   kXyzi          MulRan / generic: interleaved x y z intensity
#include <cstdint>
#include <string>
#include <vector>

#include "liraco/data/lidar_scan.hpp"

namespace liraco {

enum class LidarBinLayout { kOrrPlanar, kBoreas6, kXyzi };
LidarBinLayout lidar_layout_from_name(const std::string& name);  // throws std::invalid_argument
const char* lidar_layout_name(LidarBinLayout layout);
int floats_per_point(LidarBinLayout layout);

// Throws InputError (naming `name`) on a size that is not a whole number of records, on
// non-finite coordinates and on an empty scan.
LidarScan decode_lidar_bin(const std::vector<std::uint8_t>& bytes, LidarBinLayout layout,
                           const std::string& name);
LidarScan load_lidar_bin(const std::string& path, LidarBinLayout layout);

std::vector<std::uint8_t> encode_lidar_bin(const LidarScan& scan, LidarBinLayout layout);
void write_lidar_bin(const std::string& path, const LidarScan& scan, LidarBinLayout layout);

}  // namespace liraco
