#pragma once
// LiDAR scans as text: a point per line, `x,y,z[,intensity[,ring]]`, comma- or space-separated
// (RADIATE's velo_lidar/*.csv: x,y,z,intensity,ring and no header). A first line that is not
// numbers is a header naming the columns (x, y, z, intensity or i, ring); there is no header
// otherwise, and the first line is a point.
#include <string>

#include "liraco/data/lidar_scan.hpp"

namespace liraco {

// Throws InputError naming `name` and the line for a short or non-numeric line, a non-finite
// coordinate, or no points at all.
LidarScan parse_lidar_text(const std::string& text, const std::string& name);
std::string format_lidar_text(const LidarScan& scan);  // x,y,z,intensity,ring; no header

}  // namespace liraco
