#pragma once
// LiDAR scans in PCL's PCD format, DATA ascii or binary (binary_compressed is refused, naming
// the file). Fields x, y and z are needed; intensity, ring and t/time are read when present.
// Points with a NaN coordinate (an organised cloud's missing returns) are dropped, as PCL does.
#include <cstdint>
#include <string>
#include <vector>

#include "liraco/data/lidar_scan.hpp"

namespace liraco {

LidarScan decode_lidar_pcd(const std::vector<std::uint8_t>& bytes, const std::string& name);
std::vector<std::uint8_t> encode_lidar_pcd(const LidarScan& scan, bool binary);  // x y z intensity

}  // namespace liraco
