#pragma once
// What every search sees of a cost (docs/design.md, "Architecture"): the sums at an extrinsic
// and a LiDAR time offset, their parts (the resampled uncertainty), the same data scored by
// another objective (the staged search), and coarser copies (the global search's pyramid).
// CostFunction is the engine's implementation; another back-end or cost implements this and
// the optimiser, global search, landscapes, profiles and curvature take it unchanged.
#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <vector>

#include "liraco/cost/cost_value.hpp"

namespace liraco {

class ExtrinsicObjective {
 public:
  virtual ~ExtrinsicObjective() = default;

  // The sums at T_radar_lidar with the LiDAR scans taken lidar_time_offset_s after their stamps.
  virtual CostValue evaluate_at(const Eigen::Isometry3d& T_radar_lidar, double lidar_time_offset_s) const = 0;
  // The sums in parts whose total is evaluate's: `sectors` parts a frame, frame-major (an
  // implementation may lower `sectors`, to 1 at least, where its objective needs frames whole).
  virtual std::vector<CostValue> evaluate_sectors(const Eigen::Isometry3d& T_radar_lidar, int& sectors) const = 0;
  // Each frame's sweep, numbered from 0: the units the uncertainty resamples.
  virtual std::vector<std::size_t> sweep_of_frame() const = 0;
  // The LiDAR points scored, over all frames.
  virtual std::size_t point_count() const = 0;
  // The value of another objective than the configured one, at the configured time offset.
  virtual double objective_as(const Eigen::Isometry3d& T_radar_lidar, Objective objective) const = 0;
  // The configured objective, its options and the LiDAR time offset evaluate uses.
  virtual const CostOptions& options() const = 0;
  // The same objective on radar cells merged `cell_factor` x `cell_factor` (largest weight kept)
  // and every `point_stride`-th LiDAR point: a level of the global search's pyramid.
  virtual std::unique_ptr<ExtrinsicObjective> coarsened(int cell_factor, int point_stride) const = 0;

  CostValue evaluate(const Eigen::Isometry3d& T_radar_lidar) const {
    return evaluate_at(T_radar_lidar, options().lidar_time_offset_s);
  }
  double objective(const Eigen::Isometry3d& T_radar_lidar) const { return evaluate(T_radar_lidar).objective(options()); }
  double objective_at(const Eigen::Isometry3d& T_radar_lidar, double lidar_time_offset_s) const {
    return evaluate_at(T_radar_lidar, lidar_time_offset_s).objective(options());
  }
};

}  // namespace liraco
