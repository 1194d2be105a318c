#pragma once
// A frame made ready for cost evaluation: the sweep's occupancy and index, and the LiDAR
// points (LiDAR frame) after preprocessing.
#include <limits>
#include <memory>
#include <optional>

#include <Eigen/Geometry>

#include <vector>

#include "liraco/occupancy/restrainer.hpp"
#include "liraco/data/frame.hpp"
#include "liraco/index/containment_index.hpp"
#include "liraco/index/posed_frusta_index.hpp"
#include "liraco/io/dataset.hpp"
#include "liraco/lidar/ground_removal.hpp"
#include "liraco/motion/firing_times.hpp"
#include "liraco/motion/planar_motion.hpp"
#include "liraco/occupancy/occupancy_grid.hpp"

namespace liraco {

struct LidarPreprocessOptions {
  double min_range_m = 0.0;  // e.g. 2 m drops the vehicle's own body
  double max_range_m = std::numeric_limits<double>::infinity();
  GroundRemovalOptions ground;
  bool beam_density_weighting = false;  // weigh points by their ring's elevation spacing
  bool operator==(const LidarPreprocessOptions&) const = default;
};

// How the sweep's motion is handled.
struct MotionOptions {
  // Pose every frustum by its row's time in the radar frame at each LiDAR scan's stamp (one
  // prepared frame per (sweep, scan) pair) and deskew the scans. Needs ego-motion per sweep.
  bool compensate = false;
  bool operator==(const MotionOptions&) const = default;
};

struct PreparedFrame {
  std::shared_ptr<const OccupancyGrid> grid;
  std::shared_ptr<const ContainmentIndex> index;   // the sweep's frusta (posed when compensated)
  std::shared_ptr<const PosedFrustaIndex> posed;   // when motion-compensated: `index` itself, typed
  std::optional<EgoMotion> motion;                 // the sweep's, for the LiDAR time offset
  std::int64_t reference_time_us = 0;              // the stamp of the LiDAR scan(s)
  std::vector<float> x_m, y_m, z_m;
  std::vector<float> weight;  // per point; empty: all 1
  // Deskewing, when motion-compensated: the radar's planar motion from each point's firing time
  // to the scan's stamp, p_stamp = R(theta) (T_radar_lidar p) + t, applied after the extrinsic
  // being evaluated -- so the deskew is exact for every candidate extrinsic, not a nominal one.
  // Held as the firing time (2 bytes a point) and the sweep's twist; deskew_step evaluates it.
  FiringTimes deskew_times;
  PlanarTwist deskew_twist;
  bool deskewed() const { return !deskew_times.empty(); }
  PlanarStep deskew_step(std::size_t i) const { return planar_step(deskew_twist, deskew_times.at_s(i)); }
  std::size_t ground_points_removed = 0;
  std::size_t size() const { return x_m.size(); }
  const char* index_name() const { return index->name(); }
  // Point i in the radar frame under T_radar_lidar, deskewed when motion-compensated (the scalar
  // form of what the cost kernel computes).
  Eigen::Vector3d radar_point(std::size_t i, const Eigen::Isometry3d& T_radar_lidar) const;
};

// The scan as the cost sees it: weighed by its rings' spacing (when `weigh_rings`; before the
// crop, so the rings are found from every point), cropped to the options' ranges, its ground
// removed (counted into `ground_removed`).
LidarScan preprocessed_scan(const LidarScan& source, const LidarPreprocessOptions& options, bool weigh_rings,
                            std::size_t& ground_removed);

// The frame with only the points given (indices into it), each with its weight and firing time.
PreparedFrame frame_with_points(const PreparedFrame& frame, const std::vector<std::uint32_t>& points);

struct PrepareOptions {
  OccupancyOptions occupancy;
  LidarPreprocessOptions lidar;
  IndexKind index = IndexKind::kAuto;
  MotionOptions motion;
  // Equal options prepare the same frames from the same dataset.
  bool operator==(const PrepareOptions&) const = default;
};

// One prepared frame, or one per LiDAR scan when motion-compensated. Throws InputError naming
// the sweep when no LiDAR point is left after cropping, or when compensation lacks ego-motion.
std::vector<PreparedFrame> prepare_frame(const Frame& frame, const PrepareOptions& options, double dataset_min_range_m);
std::vector<PreparedFrame> prepare_frames(const std::vector<Frame>& frames, const PrepareOptions& options,
                                          double dataset_min_range_m);
// The dataset's frames; deferred ones each read (io/dataset.hpp, read_frame) and prepared in
// turn, so at most one raw frame a thread is held beside the prepared ones.
std::vector<PreparedFrame> prepare_frames(const Dataset& dataset, const PrepareOptions& options);

}  // namespace liraco
