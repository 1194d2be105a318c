#pragma once
// Batches of nearby points for Embree's point query: one ball query per group instead of one
// query per point. Each traversal of the BVH is shared by the group, and the callback tests
// every point of the group exactly, so the answers are those of single-point queries. The
// kernel's points come in scan order, so consecutive points are usually neighbours.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace liraco {

inline constexpr int kMaxBallGroupPoints = 16;   // callbacks keep one bit per point
inline constexpr double kMaxBallGroupExtentM = 1.0;  // small, so the ball meets few primitives beyond the points' own

struct BallGroup {
  std::array<std::size_t, kMaxBallGroupPoints> member{};  // indices into the batch
  int count = 0;
  double centre_x = 0.0, centre_y = 0.0, centre_z = 0.0;
  double radius_m = 0.0;  // every member lies within it of the centre
};

// Calls on_group(const BallGroup&) for groups of consecutive selected points (selected(k)) whose
// box stays within kMaxBallGroupExtentM on every axis; every selected point is in one group.
template <typename Selected, typename OnGroup>
void for_each_ball_group(const double* x, const double* y, const double* z, std::size_t n, Selected selected,
                         OnGroup on_group) {
  BallGroup group;
  std::array<double, 3> lo{}, hi{};
  const auto flush = [&]() {
    if (group.count == 0) return;
    group.centre_x = 0.5 * (lo[0] + hi[0]);
    group.centre_y = 0.5 * (lo[1] + hi[1]);
    group.centre_z = 0.5 * (lo[2] + hi[2]);
    // Padded for rounding (a larger ball only meets more primitives, which test exactly); plain
    // sqrt, as std::hypot's three-argument form costs a division and scaling.
    const double dx = hi[0] - lo[0], dy = hi[1] - lo[1], dz = hi[2] - lo[2];
    group.radius_m = 0.5 * std::sqrt(dx * dx + dy * dy + dz * dz) * (1.0 + 1e-9) + 1e-9;
    on_group(static_cast<const BallGroup&>(group));
    group.count = 0;
  };
  for (std::size_t k = 0; k < n; ++k) {
    if (!selected(k)) continue;
    const std::array<double, 3> p{x[k], y[k], z[k]};
    if (group.count > 0) {
      std::array<double, 3> grown_lo = lo, grown_hi = hi;
      double extent = 0.0;
      for (int a = 0; a < 3; ++a) {
        grown_lo[a] = std::min(lo[a], p[a]);
        grown_hi[a] = std::max(hi[a], p[a]);
        extent = std::max(extent, grown_hi[a] - grown_lo[a]);
      }
      if (group.count == kMaxBallGroupPoints || extent > kMaxBallGroupExtentM) {
        flush();
        lo = hi = p;
      } else {
        lo = grown_lo, hi = grown_hi;
      }
    } else {
      lo = hi = p;
    }
    group.member[static_cast<std::size_t>(group.count++)] = k;
  }
  flush();
}

}  // namespace liraco
