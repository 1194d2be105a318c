#pragma once
// phi(T) = sum over frames and LiDAR points p of 1[T p in G] * H * I (DESIGN.md), a pure
// function of (frames, options, T); immutable once built. Points are evaluated in parallel in fixed blocks whose
// partial sums are added in block order, so the value does not depend on the thread count.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "liraco/cost/direction_groups.hpp"
#include "liraco/cost/extrinsic_objective.hpp"
#include "liraco/cost/prepared_frame.hpp"

namespace liraco {

class CostFunction final : public ExtrinsicObjective {
 public:
  CostFunction(std::vector<PreparedFrame> frames, CostOptions options);
  CostValue evaluate_at(const Eigen::Isometry3d& T_radar_lidar, double lidar_time_offset_s) const override;
  // The value per prepared frame (frame order; their sum is evaluate's value, summed in the same
  // block order, so it does not depend on the thread count either).
  std::vector<CostValue> evaluate_frames(const Eigen::Isometry3d& T_radar_lidar) const;
  // Each frame's points in `sectors` runs of consecutive direction blocks (the points' order is
  // by direction, so a run is a sector of the sweep), frame-major: values[f * sectors + s].
  // The coverage objective needs each frame's cells whole: it always has one sector a frame, and
  // `sectors` is set to 1.
  std::vector<CostValue> evaluate_sectors(const Eigen::Isometry3d& T_radar_lidar, int& sectors) const override;
  // Each prepared frame's sweep, numbered from 0 in order of first use: the frames of one sweep
  // (a motion-compensated sweep is paired with several LiDAR scans) share a number.
  std::vector<std::size_t> sweep_of_frame() const override;
  double objective_as(const Eigen::Isometry3d& T_radar_lidar, Objective objective) const override;
  const CostOptions& options() const override { return options_; }
  // coarsen_frames (cost/occupancy_pyramid.hpp) of these frames, the same options.
  std::unique_ptr<ExtrinsicObjective> coarsened(int cell_factor, int point_stride) const override;
  // The same prepared frames (shared, not copied: O(1)) with another configured LiDAR time offset.
  CostFunction with_lidar_time_offset_s(double offset_s) const;
  // The same prepared frames (O(1)) scored with other options: another objective, restrainer,
  // coverage options, threads or time offset.
  CostFunction with_options(const CostOptions& options) const;
  // T_radar_lidar as applied to one frame's points (with the time offset's motion).
  Eigen::Isometry3d frame_transform(std::size_t frame, const Eigen::Isometry3d& T_radar_lidar,
                                    double lidar_time_offset_s) const;
  const std::vector<PreparedFrame>& frames() const { return prepared_->frames; }
  std::size_t point_count() const override;
  // What evaluation holds for the LiDAR points: coordinates, weights, deskew times and the
  // direction groups (not the occupancy grids and indexes, which scale with the sweeps).
  std::size_t point_bytes() const;

 private:
  struct Block {
    std::size_t frame, begin, end;
  };
  CostValue evaluate_with(const Eigen::Isometry3d& T_radar_lidar, double lidar_time_offset_s, Objective objective) const;
  std::vector<CostValue> evaluate_parts(const Eigen::Isometry3d& T_radar_lidar, double lidar_time_offset_s,
                                        Objective objective) const;
  CostValue evaluate_block(const Block& block, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) const;
  std::vector<CostValue> evaluate_coverage(const std::vector<Eigen::Matrix3d>& R, const std::vector<Eigen::Vector3d>& t,
                                           int threads) const;

  // Built once by the constructor and never changed: copies share it.
  struct Prepared {
    std::vector<PreparedFrame> frames;  // points in direction order (direction_groups.hpp)
    std::vector<DirectionGroups> groups;  // per frame
    std::vector<Block> blocks;
  };
  std::shared_ptr<const Prepared> prepared_;
  CostOptions options_;
};

// The contained frustum of every point of one frame under T (for tests and analysis): the index's
// answer, for posed frusta the one with the largest I.
std::vector<Containment> locate_points(const PreparedFrame& frame, const Eigen::Isometry3d& T_radar_lidar);

}  // namespace liraco
