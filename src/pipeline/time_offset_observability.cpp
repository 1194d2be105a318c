#include "liraco/pipeline/time_offset_observability.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace liraco {
namespace {

// The median horizontal range of the points within ~6 deg of the LiDAR's horizon (where the
// radar's band lies), from every 7th point (a prime: no ring layout of 2^k beams aliases with it).
double median_horizontal_range_m(const std::vector<PreparedFrame>& frames) {
  std::vector<double> ranges;
  for (const PreparedFrame& frame : frames)
    for (std::size_t i = 0; i < frame.size(); i += 7) {
      const double r = std::hypot(frame.x_m[i], frame.y_m[i]);
      if (std::abs(frame.z_m[i]) <= 0.1 * r) ranges.push_back(r);
    }
  if (ranges.empty()) return 0.0;
  std::nth_element(ranges.begin(), ranges.begin() + static_cast<std::ptrdiff_t>(ranges.size() / 2), ranges.end());
  return ranges[ranges.size() / 2];
}

}  // namespace

std::string TimeOffsetObservability::reason() const {
  std::ostringstream out;
  out.precision(2);
  out << "the frames' motions differ too little to tell a time offset from yaw / t_x / t_y: over the searched span "
         "they move points at "
      << std::fixed << range_m << " m only " << unabsorbed_shift_m << " m apart (RMS), under one range cell ("
      << cell_m << " m)";
  return out.str();
}

TimeOffsetObservability time_offset_observability(const std::vector<PreparedFrame>& frames, double cell_m,
                                                  double span_ms) {
  TimeOffsetObservability out;
  out.range_m = median_horizontal_range_m(frames);
  out.cell_m = cell_m;
  std::vector<const EgoMotion*> motions;
  for (const PreparedFrame& frame : frames)
    if (frame.motion) motions.push_back(&*frame.motion);
  if (motions.empty()) return out;
  double vx = 0.0, vy = 0.0, w = 0.0;
  for (const EgoMotion* m : motions) vx += m->vx_mps, vy += m->vy_mps, w += m->yaw_rate_radps;
  const double moving = static_cast<double>(motions.size());
  vx /= moving, vy /= moving, w /= moving;
  double sum_sq = 0.0;
  for (const EgoMotion* m : motions) {
    const double shift_mps = std::hypot(m->vx_mps - vx, m->vy_mps - vy) + std::abs(m->yaw_rate_radps - w) * out.range_m;
    sum_sq += shift_mps * shift_mps;
  }
  const double n = static_cast<double>(frames.size());  // a frame without motion moves as the mean
  out.unabsorbed_shift_m = std::abs(span_ms) * 1e-3 * std::sqrt(sum_sq / n);
  return out;
}

}  // namespace liraco
