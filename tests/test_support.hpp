#pragma once
// Helpers shared by the tests: where the real data is, scratch folders, small simulated sets.
#include <functional>
#include <string>
#include <vector>

#include "liraco/cost/prepared_frame.hpp"

#include "liraco/index/containment_index.hpp"
#include "liraco/io/dataset.hpp"
#include "liraco/synth/synthetic_dataset.hpp"

namespace liraco::test {

// ../shared/data/<name>, or "" when absent (the caller then skips with a message).
std::string shared_data(const std::string& name);
#define LIRACO_REQUIRE_SHARED(var, name)                                                   \
  const std::string var = ::liraco::test::shared_data(name);                              \
  if (var.empty()) GTEST_SKIP() << "../shared/data/" << name << " is absent: real-data test skipped"

// A fresh empty folder under the system temp dir, unique per call.
std::string scratch_dir(const std::string& label);

// A small simulated dataset (few LiDAR beams, few frames), written once per process per key.
std::string small_synthetic_dataset(DatasetLayout layout, int frames, int lidar_beams, std::uint64_t seed,
                                    const Xi& truth_xi);

// A small simulated drive: Boreas layout, 32 LiDAR beams 0.4 deg apart in azimuth, 10 m/s,
// turning at `yaw_rate_degps`, the truth xi (0.3, -0.2, 1.5 deg, 0.1, -0.05, 0.25 m).
SyntheticDatasetOptions small_drive(int frames, double yaw_rate_degps);

// A frame over a 400 x 400 sweep (0.1 m bins, rows 0.9 deg apart), with the polar index and
// no LiDAR points: each row's cell is set to 200 at every range `ranges_hit(azimuth_rad)` gives
// for five rays across the row's 0.9 deg.
PreparedFrame polar_frame_of_walls(const std::function<std::vector<double>(double azimuth_rad)>& ranges_hit);

// Independent reference: every occupied frustum tested on its own, in long double; the
// largest weight of the frusta that hold the point.
Containment reference_locate(const OccupancyGrid& grid, double x, double y, double z);

}  // namespace liraco::test
