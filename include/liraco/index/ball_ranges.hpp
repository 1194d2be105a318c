#pragma once
// Ranges of consecutive batch points for Embree's ball queries (both Embree indexes): one BVH traversal is
// shared by the selected points of a range, which the callback reads in place and tests exactly, so the
// answers are those of single-point queries. The kernel's points come in direction order, so
// consecutive points are usually neighbours along a ring.
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace liraco {

// How far a range may grow: at most `max_points` batch points, the selected ones within
// `reach_m` of its first selected one on every axis.
struct BallRangeLimits {
  std::size_t max_points;  // the callback loops over a range's points: keep it short
  double reach_m;
};

struct BallRange {
  std::size_t begin = 0, end = 0;  // batch points [begin, end); the first is selected
  double centre_x = 0.0, centre_y = 0.0, centre_z = 0.0;
  double radius_m = 0.0;  // every selected point lies within it of the centre
};

// Calls on_range(const BallRange&) for ranges that together hold every selected point
// (selected(k)) once; unselected points inside a range are the callback's to ignore.
template <typename Selected, typename OnRange>
void for_each_ball_range(const double* x, const double* y, const double* z, std::size_t n,
                         BallRangeLimits limits, Selected selected, OnRange on_range) {
  std::size_t k = 0;
  while (k < n) {
    while (k < n && !selected(k)) ++k;
    if (k == n) return;
    BallRange range;
    range.begin = k;
    const double first_x = x[k], first_y = y[k], first_z = z[k];
    double lo_x = first_x, lo_y = first_y, lo_z = first_z, hi_x = first_x, hi_y = first_y, hi_z = first_z;
    const std::size_t limit = std::min(n, k + limits.max_points);
    for (++k; k < limit; ++k) {
      if (!selected(k)) continue;
      if (std::abs(x[k] - first_x) > limits.reach_m || std::abs(y[k] - first_y) > limits.reach_m ||
          std::abs(z[k] - first_z) > limits.reach_m)
        break;
      lo_x = std::min(lo_x, x[k]), hi_x = std::max(hi_x, x[k]);
      lo_y = std::min(lo_y, y[k]), hi_y = std::max(hi_y, y[k]);
      lo_z = std::min(lo_z, z[k]), hi_z = std::max(hi_z, z[k]);
    }
    range.end = k;
    range.centre_x = 0.5 * (lo_x + hi_x);
    range.centre_y = 0.5 * (lo_y + hi_y);
    range.centre_z = 0.5 * (lo_z + hi_z);
    // Padded for rounding (a larger ball only meets more primitives, which test exactly).
    const double dx = hi_x - lo_x, dy = hi_y - lo_y, dz = hi_z - lo_z;
    range.radius_m = 0.5 * std::sqrt(dx * dx + dy * dy + dz * dz) * (1.0 + 1e-9) + 1e-9;
    on_range(static_cast<const BallRange&>(range));
  }
}

}  // namespace liraco
