// Time-offset observability: zero when every frame moves alike (one extrinsic absorbs any
// offset), the analytic shift when the frames' speeds or yaw rates differ, measured at the
// median range of the points near the LiDAR's horizon (not the ground's).
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "liraco/pipeline/time_offset_observability.hpp"

using namespace liraco;

namespace {

constexpr double kCellM = 0.0438;

// Points at 20 m on the horizon and ground points 2 m below at 5 m, which must not count.
PreparedFrame frame_moving(std::optional<EgoMotion> motion) {
  PreparedFrame frame;
  frame.motion = motion;
  for (int i = 0; i < 4000; ++i) {
    const double azimuth = i * 0.01;
    const bool ground = i % 4 == 0;
    const double r = ground ? 5.0 : 20.0;
    frame.x_m.push_back(static_cast<float>(r * std::cos(azimuth)));
    frame.y_m.push_back(static_cast<float>(r * std::sin(azimuth)));
    frame.z_m.push_back(ground ? -2.0f : 0.3f);
  }
  return frame;
}

EgoMotion motion(double vx_mps, double yaw_rate_radps) {
  EgoMotion m;
  m.vx_mps = m.speed_mps = vx_mps;
  m.yaw_rate_radps = yaw_rate_radps;
  return m;
}

std::vector<PreparedFrame> frames_of(const std::vector<std::optional<EgoMotion>>& motions) {
  std::vector<PreparedFrame> frames;
  for (const auto& m : motions) frames.push_back(frame_moving(m));
  return frames;
}

TimeOffsetObservability seen_over(const std::vector<std::optional<EgoMotion>>& motions, double span_ms) {
  return time_offset_observability(frames_of(motions), kCellM, span_ms);
}

}  // namespace

TEST(TimeOffsetObservability, FramesThatMoveAlikeCannotTellAnOffset) {
  const TimeOffsetObservability seen =
      seen_over({motion(8.0, 0.26), motion(8.0, 0.26), motion(8.0, 0.26)}, 20.0);
  EXPECT_NEAR(seen.range_m, 20.0, 1e-4);
  EXPECT_DOUBLE_EQ(seen.cell_m, kCellM);
  EXPECT_NEAR(seen.unabsorbed_shift_m, 0.0, 1e-12);
  EXPECT_FALSE(seen.observable());
  EXPECT_NE(seen.reason().find("yaw / t_x / t_y"), std::string::npos);
  // Without ego-motion the offset moves nothing at all.
  EXPECT_FALSE(seen_over({std::nullopt, std::nullopt}, 50.0).observable());
}

TEST(TimeOffsetObservability, DifferentYawRatesOrSpeedsGiveTheAnalyticShift) {
  // Yaw rates 0.1 and 0.3 rad/s: each 0.1 rad/s from the mean, 2 m/s at 20 m; over 30 ms, 6 cm.
  const TimeOffsetObservability turning =
      seen_over({motion(8.0, 0.1), motion(8.0, 0.3)}, 30.0);
  EXPECT_NEAR(turning.unabsorbed_shift_m, 0.06, 1e-5);
  EXPECT_TRUE(turning.observable());
  EXPECT_FALSE(seen_over({motion(8.0, 0.1), motion(8.0, 0.3)}, 20.0).observable());
  // Speeds 5 and 9 m/s on a straight road: 2 m/s from the mean each.
  EXPECT_NEAR(seen_over({motion(5.0, 0.0), motion(9.0, 0.0)}, 30.0).unabsorbed_shift_m,
              0.06, 1e-9);
  // A frame without ego-motion moves as the mean of the others: it adds nothing to the sum and
  // one frame to the count.
  EXPECT_NEAR(seen_over({motion(5.0, 0.0), motion(9.0, 0.0), std::nullopt}, 30.0)
                  .unabsorbed_shift_m,
              0.06 * std::sqrt(2.0 / 3.0), 1e-9);
}
