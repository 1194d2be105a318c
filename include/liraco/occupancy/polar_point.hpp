#pragma once
// Where a radar-frame point falls in a sweep's polar grid. Every containment index uses these
// same functions, so they agree exactly on cell edges.
#include <algorithm>
#include <cmath>

#include "liraco/geometry/rotation.hpp"
#include "liraco/occupancy/occupancy_grid.hpp"

namespace liraco {

struct BandSample {
  bool in_band = false;  // inside the height band |z| <= r tan(dB_V/2) and the range limits
  int bin = -1;
  double half_height_m = 0.0;  // r tan(dB_V/2)
  double z_m = 0.0;
  // The regular row when the caller already knows it (regular sweeps; -1 between rows), or
  // kRowUnknown for the index to work out.
  int regular_row = kRowUnknown;
  static constexpr int kRowUnknown = -2;
};

inline BandSample band_sample(const OccupancyGrid& grid, double x, double y, double z) {
  BandSample sample;
  const double r2 = x * x + y * y;
  const double tan2 = grid.tan_half_vertical * grid.tan_half_vertical;
  if (z * z > r2 * tan2) return sample;
  const double r = std::sqrt(r2);
  const double u = (r - grid.range.offset_m) * grid.inverse_resolution - grid.range.bin_centre_fraction + 0.5;
  const double bin = std::floor(u);
  if (bin < grid.min_bin || bin > grid.max_bin) return sample;
  sample.in_band = true;
  sample.bin = static_cast<int>(bin);
  sample.half_height_m = r * grid.tan_half_vertical;
  sample.z_m = z;
  return sample;
}

// Offset of an azimuth in [-pi, pi] past a lower edge in [-2 pi, 4 pi), wrapped into [0, 2 pi).
inline double azimuth_past_rad(double azimuth_rad, double lower_rad) {
  double offset = azimuth_rad - lower_rad;
  while (offset < 0.0) offset += 2.0 * kPi;
  while (offset >= 2.0 * kPi) offset -= 2.0 * kPi;
  return offset;
}

// atan2 to within 2e-10 rad (an odd polynomial after octant reduction), several times faster
// than libm's; callers fall back to std::atan2 wherever the error could matter. Written without
// branches so that the cost kernel's batch loop vectorises it.
__attribute__((always_inline)) inline double fast_atan2(double y, double x) {
  constexpr double kTanPiOver8 = 0.41421356237309503;
  const double ax = std::abs(x), ay = std::abs(y);
  const bool y_major = ay > ax;
  const double hi = y_major ? ay : ax, lo = y_major ? ax : ay;
  const double t0 = lo / (hi > 0.0 ? hi : 1.0);  // (0, 0) gives 0, as std::atan2 does
  const bool big = t0 > kTanPiOver8;
  const double t = big ? (t0 - 1.0) / (t0 + 1.0) : t0;
  const double t2 = t * t;
  const double poly = 0.999999997018029 + t2 * (-0.3333327800937291 + t2 * (0.19997219935624572 +
                      t2 * (-0.14226554653997997 + t2 * (0.10493657261468249 + t2 * -0.05864112797732752))));
  double angle = (big ? 0.25 * kPi : 0.0) + t * poly;
  angle = y_major ? 0.5 * kPi - angle : angle;
  angle = x < 0.0 ? kPi - angle : angle;
  return y < 0.0 ? -angle : angle;
}

// fast_atan2 in single precision, to within 1e-6 rad (measured worst 4e-7, tests/test_index.cpp)
// for inputs whose larger magnitude lies in [1e-20, 1e30] once rounded to float (rounding them
// moves the angle by at most 2^-24 rad): twice the lanes of the double one, for the cost kernel's
// row guess, which decides only where the angle is at least kFastAngleFloatSafeRad from every edge.
inline constexpr double kFastAngleFloatSafeRad = 1e-5;
__attribute__((always_inline)) inline float fast_atan2f(float y, float x) {
  constexpr float kPiF = 3.14159265f, kTanPiOver8 = 0.41421356f;
  const float ax = std::abs(x), ay = std::abs(y);
  const bool y_major = ay > ax;
  const float hi = y_major ? ay : ax, lo = y_major ? ax : ay;
  const bool big = lo > kTanPiOver8 * hi;
  const float t = (big ? lo - hi : lo) / (big ? lo + hi : hi > 0.0f ? hi : 1.0f);
  const float t2 = t * t;
  const float poly = 0.99999762f + t2 * (-0.33314168f + t2 * (0.19580974f + t2 * -0.10779708f));
  float angle = (big ? 0.25f * kPiF : 0.0f) + t * poly;
  angle = y_major ? 0.5f * kPiF - angle : angle;
  angle = x < 0.0f ? kPiF - angle : angle;
  return y < 0.0f ? -angle : angle;
}

// Row of a regular grid whose azimuth interval holds the point; -1 in a gap between rows
// (dB_H narrower than the row spacing). Exact: the fast angle decides only where it is at
// least 1e-8 rad from every edge, std::atan2 decides the rest.
inline int regular_row_from_angle(const OccupancyGrid& grid, double azimuth_rad) {
  const double u = azimuth_past_rad(azimuth_rad, grid.first_row_lower_rad) * grid.inverse_azimuth_spacing;
  int row = static_cast<int>(u);
  if (row >= grid.num_rows) row = 0;  // 2 pi rounding
  const double past_lower_rad = (u - row) * grid.azimuth_spacing_rad;
  return past_lower_rad < 2.0 * grid.half_horizontal_rad ? row : -1;
}

inline int regular_row_of(const OccupancyGrid& grid, double x, double y) {
  constexpr double kSafeRad = 1e-8;
  const double approx = fast_atan2(y, x);
  const double past = azimuth_past_rad(approx, grid.first_row_lower_rad);
  const double within = past - static_cast<double>(static_cast<int>(past * grid.inverse_azimuth_spacing)) * grid.azimuth_spacing_rad;
  const bool near_edge = within < kSafeRad || within > grid.azimuth_spacing_rad - kSafeRad ||
                         std::abs(within - 2.0 * grid.half_horizontal_rad) < kSafeRad ||
                         past > 2.0 * kPi - kSafeRad;
  return regular_row_from_angle(grid, near_edge ? std::atan2(y, x) : approx);
}

// Exact test against one frustum's azimuth interval, for grids that are not regular.
inline bool azimuth_inside_row(const OccupancyGrid& grid, int row, double x, double y) {
  const double lower = grid.row_centre_rad[row] - grid.half_horizontal_rad;
  return azimuth_past_rad(std::atan2(y, x), lower) < 2.0 * grid.half_horizontal_rad;
}

}  // namespace liraco
