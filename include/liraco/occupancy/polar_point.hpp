#pragma once
// Where a radar-frame point falls in a sweep's polar grid. Every containment index uses these
// same functions, so they agree exactly on cell edges.
#include <cmath>

#include "liraco/geometry/rotation.hpp"
#include "liraco/occupancy/occupancy_grid.hpp"

namespace liraco {

struct BandSample {
  bool in_band = false;  // inside the height band |z| <= r tan(dB_V/2) and the range limits
  int bin = -1;
  double half_height_m = 0.0;  // r tan(dB_V/2)
  double z_m = 0.0;
};

inline BandSample band_sample(const OccupancyGrid& grid, double x, double y, double z) {
  BandSample sample;
  const double r2 = x * x + y * y;
  const double tan2 = grid.tan_half_vertical * grid.tan_half_vertical;
  if (z * z > r2 * tan2) return sample;
  const double r = std::sqrt(r2);
  const double u = (r - grid.range.offset_m) / grid.range.resolution_m - grid.range.bin_centre_fraction + 0.5;
  const double bin = std::floor(u);
  if (bin < grid.min_bin || bin > grid.max_bin) return sample;
  sample.in_band = true;
  sample.bin = static_cast<int>(bin);
  sample.half_height_m = r * grid.tan_half_vertical;
  sample.z_m = z;
  return sample;
}

// Offset of an azimuth past a lower edge, wrapped into [0, 2 pi).
inline double azimuth_past_rad(double azimuth_rad, double lower_rad) {
  double offset = std::fmod(azimuth_rad - lower_rad, 2.0 * kPi);
  if (offset < 0.0) offset += 2.0 * kPi;
  return offset;
}

// Row of a regular grid whose azimuth interval holds the point; -1 in a gap between rows
// (dB_H narrower than the row spacing).
inline int regular_row_of(const OccupancyGrid& grid, double x, double y) {
  const double u = azimuth_past_rad(std::atan2(y, x), grid.first_row_lower_rad) / grid.azimuth_spacing_rad;
  int row = static_cast<int>(u);
  if (row >= grid.num_rows) row = 0;  // 2 pi rounding
  const double past_lower_rad = (u - row) * grid.azimuth_spacing_rad;
  return past_lower_rad < 2.0 * grid.half_horizontal_rad ? row : -1;
}

// Exact test against one frustum's azimuth interval, for grids that are not regular.
inline bool azimuth_inside_row(const OccupancyGrid& grid, int row, double x, double y) {
  const double lower = grid.row_centre_rad[row] - grid.half_horizontal_rad;
  return azimuth_past_rad(std::atan2(y, x), lower) < 2.0 * grid.half_horizontal_rad;
}

}  // namespace liraco
