#pragma once
// A frame made ready for cost evaluation: the sweep's occupancy and index, and the LiDAR
// points (LiDAR frame) after preprocessing.
#include <limits>
#include <memory>
#include <vector>

#include "liraco/data/frame.hpp"
#include "liraco/index/containment_index.hpp"
#include "liraco/lidar/ground_removal.hpp"
#include "liraco/occupancy/occupancy_grid.hpp"

namespace liraco {

struct LidarPreprocessOptions {
  double min_range_m = 0.0;  // e.g. 2 m drops the vehicle's own body
  double max_range_m = std::numeric_limits<double>::infinity();
  GroundRemovalOptions ground;
  bool beam_density_weighting = false;  // weigh points by their ring's elevation spacing
};

struct PreparedFrame {
  std::shared_ptr<const OccupancyGrid> grid;
  std::shared_ptr<const ContainmentIndex> index;
  std::vector<float> x_m, y_m, z_m;
  std::vector<float> weight;  // per point; empty: all 1
  std::size_t ground_points_removed = 0;
  std::size_t size() const { return x_m.size(); }
};

struct PrepareOptions {
  OccupancyOptions occupancy;
  LidarPreprocessOptions lidar;
  IndexKind index = IndexKind::kAuto;
};

// Throws InputError naming the sweep when a frame has no LiDAR point left after cropping.
PreparedFrame prepare_frame(const Frame& frame, const PrepareOptions& options, double dataset_min_range_m);
std::vector<PreparedFrame> prepare_frames(const std::vector<Frame>& frames, const PrepareOptions& options,
                                          double dataset_min_range_m);

}  // namespace liraco
