#pragma once
// One LiDAR file in any of the formats a layout may name (layout_description.hpp).
#include <cstdint>
#include <string>

#include "liraco/data/lidar_scan.hpp"
#include "liraco/io/layout_description.hpp"

namespace liraco {

// Throws InputError naming the file. The scan's time is `time_us` (what the layout says it is).
LidarScan load_lidar_file(const std::string& path, LidarFileFormat format, std::int64_t time_us);
void write_lidar_file(const std::string& path, const LidarScan& scan, LidarFileFormat format);

}  // namespace liraco
