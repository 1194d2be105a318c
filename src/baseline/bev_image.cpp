#include "liraco/baseline/bev_image.hpp"

#include <cmath>

#include "liraco/geometry/rotation.hpp"

namespace liraco {

BevImage radar_bev(const RadarSweep& sweep, const BevGrid& grid, double v_threshold, double min_range_m) {
  const int n = grid.size();
  BevImage image{grid, std::vector<float>(static_cast<std::size_t>(n) * n, 0.0f)};
  const double first_centre = sweep.row_centre_azimuth_rad(0);
  const double spacing = sweep.azimuth_spacing_rad();
  for (int row = 0; row < n; ++row) {
    for (int column = 0; column < n; ++column) {
      const double x = grid.x_of_row(row), y = grid.x_of_row(column);
      const double range = std::hypot(x, y);
      if (range < min_range_m) continue;
      const int bin = static_cast<int>(std::lround((range - sweep.range.offset_m) / sweep.range.resolution_m -
                                                   sweep.range.bin_centre_fraction));
      if (bin < 0 || bin >= sweep.num_bins) continue;
      double past = std::atan2(y, x) - first_centre;
      past -= 2.0 * kPi * std::floor(past / (2.0 * kPi));
      const int azimuth_row = static_cast<int>(std::lround(past / spacing)) % sweep.num_rows;
      if (!sweep.row_valid[azimuth_row]) continue;
      const unsigned power = sweep.power_at(azimuth_row, bin);
      if (power > v_threshold)
        image.pixels[static_cast<std::size_t>(row) * n + column] = static_cast<float>(power / 255.0);
    }
  }
  return image;
}

BevImage lidar_bev(const LidarScan& scan, const Eigen::Isometry3d& T_radar_lidar, const BevGrid& grid,
                   double band_m) {
  const int n = grid.size();
  BevImage image{grid, std::vector<float>(static_cast<std::size_t>(n) * n, 0.0f)};
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3d p = T_radar_lidar * Eigen::Vector3d(scan.x_m[i], scan.y_m[i], scan.z_m[i]);
    if (std::abs(p.z()) > band_m) continue;
    const int row = static_cast<int>(std::floor((p.x() + grid.half_extent_m) / grid.resolution_m));
    const int column = static_cast<int>(std::floor((p.y() + grid.half_extent_m) / grid.resolution_m));
    if (row < 0 || row >= n || column < 0 || column >= n) continue;
    image.pixels[static_cast<std::size_t>(row) * n + column] += 1.0f;
  }
  for (float& value : image.pixels) value = std::log1p(value);
  return image;
}

}  // namespace liraco
