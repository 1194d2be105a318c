#pragma once
// Bird's-eye images of a radar sweep and of a LiDAR scan in the radar frame, on one square grid
// centred on the radar: pixel (row, column) covers x in [row * res - half, ...), y likewise
// along the columns (x = r cos az, y = r sin az). The baselines compare them as images.
#include <Eigen/Geometry>
#include <vector>

#include "liraco/data/lidar_scan.hpp"
#include "liraco/data/radar_sweep.hpp"

namespace liraco {

struct BevGrid {
  double resolution_m = 0.3;
  double half_extent_m = 60.0;
  int size() const { return static_cast<int>(2.0 * half_extent_m / resolution_m); }
  double x_of_row(double row) const { return (row + 0.5) * resolution_m - half_extent_m; }
};

struct BevImage {
  BevGrid grid;
  std::vector<float> pixels;  // size x size, row-major
  float at(int row, int column) const { return pixels[static_cast<std::size_t>(row) * grid.size() + column]; }
};

// Each pixel holds the sweep's power there (nearest row and bin), kept where it exceeds
// `v_threshold` (the occupancy's V_th), scaled to [0, 1]; zero elsewhere and below min_range_m.
BevImage radar_bev(const RadarSweep& sweep, const BevGrid& grid, double v_threshold, double min_range_m);

// log(1 + the number of points) per pixel, of the points that T_radar_lidar puts within
// +-band_m of the radar's plane (the ground and the tree tops are not what the radar sees).
BevImage lidar_bev(const LidarScan& scan, const Eigen::Isometry3d& T_radar_lidar, const BevGrid& grid,
                   double band_m);

}  // namespace liraco
