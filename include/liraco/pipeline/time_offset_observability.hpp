#pragma once
// Whether the frames can tell a LiDAR time offset at all. An offset d moves frame k's points by
// the radar's own motion over d -- a turn w_k d and a shift v_k d -- and whatever every frame
// shares, one extrinsic absorbs (yaw and t_x / t_y). Only how the frames' motions differ is
// left: at a point's range r, up to d (|v_k - v| + |w_k - w| r) from the mean motion (v, w).
// On a log driven at one speed and yaw rate (or one sweep) that is zero, and an "estimated"
// offset is noise that moves yaw and t_x with it (on a simulated turn at 15 deg/s, +20 ms took
// yaw 0.35 deg and t_x 16 cm off). The search runs only when, over the searched span, the RMS
// over the frames of that shift at the median range of the scored points near the LiDAR's
// horizon reaches one radar range cell.
#include <string>
#include <vector>

#include "liraco/cost/prepared_frame.hpp"

namespace liraco {

struct TimeOffsetObservability {
  double unabsorbed_shift_m = 0.0;  // the RMS over frames, over the searched span, at range_m
  double range_m = 0.0;             // the median horizontal range of the points near the horizon
  double cell_m = 0.0;              // the radar's range resolution: what the search needs
  bool observable() const { return unabsorbed_shift_m >= cell_m; }
  std::string reason() const;  // one line, why not observable
};

// The prepared frames as evaluated (cropped, ground removed); `span_ms` the largest offset searched
// from the current one. A frame without ego-motion moves as the mean (it adds nothing).
TimeOffsetObservability time_offset_observability(const std::vector<PreparedFrame>& frames, double cell_m,
                                                  double span_ms);

}  // namespace liraco
