#pragma once
// phi(T) = sum over frames and LiDAR points p of 1[T p in G] * H * I (DESIGN.md), a pure
// function of (frames, options, T); immutable once built. Points are evaluated in parallel in fixed blocks whose
// partial sums are added in block order, so the value does not depend on the thread count.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "liraco/cost/cell_coverage.hpp"
#include "liraco/cost/objective.hpp"
#include "liraco/cost/direction_groups.hpp"
#include "liraco/cost/prepared_frame.hpp"
#include "liraco/occupancy/restrainer.hpp"

namespace liraco {

// More threads than this only fail to start (each needs its own stack); no machine this runs
// on has more cores.
constexpr int kMaxThreads = 1024;

struct CostOptions {
  Restrainer restrainer = Restrainer::kParabolic;
  Objective objective = Objective::kPhi;
  CoverageOptions coverage;  // used when objective is kCoverage
  int num_threads = 0;      // 0: OpenMP's default; at most kMaxThreads
  // The LiDAR scans were taken this long after their stamps, in the radar's clock: each frame's
  // points are moved by the sweep's ego-motion over it (frames without ego-motion are not).
  double lidar_time_offset_s = 0.0;
};

struct CostValue {
  double phi = 0.0;          // sum of H * I over contained points
  double band_weight = 0.0;  // sum of H over points in the height band and range limits
  std::int64_t contained_points = 0;
  std::int64_t band_points = 0;
  CoverageSums coverage_sums;  // filled only when the objective is kCoverage
  double normalised() const { return band_weight > 0.0 ? phi / band_weight : 0.0; }
  double coverage(const CoverageOptions& options) const {
    return coverage_sums.occupied - options.false_alarm_weight * coverage_sums.empty;
  }
  double objective(const CostOptions& options) const;
  void add(const CostValue& other);
};

class CostFunction {
 public:
  CostFunction(std::vector<PreparedFrame> frames, CostOptions options);
  CostValue evaluate(const Eigen::Isometry3d& T_radar_lidar) const {
    return evaluate_at(T_radar_lidar, options_.lidar_time_offset_s);
  }
  // As evaluate, with this LiDAR time offset instead of the configured one.
  CostValue evaluate_at(const Eigen::Isometry3d& T_radar_lidar, double lidar_time_offset_s) const;
  double objective(const Eigen::Isometry3d& T_radar_lidar) const {
    return evaluate(T_radar_lidar).objective(options_);
  }
  // The value per prepared frame (frame order; their sum is evaluate's value, summed in the same
  // block order, so it does not depend on the thread count either).
  std::vector<CostValue> evaluate_frames(const Eigen::Isometry3d& T_radar_lidar) const;
  // Each frame's points in `sectors` runs of consecutive direction blocks (the points' order is
  // by direction, so a run is a sector of the sweep), frame-major: values[f * sectors + s].
  // The coverage objective needs each frame's cells whole: it always has one sector a frame, and
  // `sectors` is set to 1.
  std::vector<CostValue> evaluate_sectors(const Eigen::Isometry3d& T_radar_lidar, int& sectors) const;
  // Each prepared frame's sweep, numbered from 0 in order of first use: the frames of one sweep
  // (a motion-compensated sweep is paired with several LiDAR scans) share a number.
  std::vector<std::size_t> sweep_of_frame() const;
  // The value of another objective than the configured one (the staged search's first stage).
  double objective_as(const Eigen::Isometry3d& T_radar_lidar, Objective objective) const;
  const CostOptions& options() const { return options_; }
  // The same prepared frames (shared, not copied: O(1)) with another configured LiDAR time offset.
  CostFunction with_lidar_time_offset_s(double offset_s) const;
  // T_radar_lidar as applied to one frame's points (with the time offset's motion).
  Eigen::Isometry3d frame_transform(std::size_t frame, const Eigen::Isometry3d& T_radar_lidar,
                                    double lidar_time_offset_s) const;
  const std::vector<PreparedFrame>& frames() const { return prepared_->frames; }
  std::size_t point_count() const;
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

// Each frame's linearised share of the total objective around `total` (the value at a reference
// pose): phi and coverage are sums over frames, so a frame's share is its own objective; the
// normalised cost N / D is not, and frame k's share is (n_k - F d_k) / D with F = N / D and D
// taken at the reference -- the shares' gradients then sum to the objective's gradient there.
std::vector<double> frame_shares(const std::vector<CostValue>& per_frame, const CostValue& total, const CostOptions& options);

// The contained frustum of every point of one frame under T (for tests and analysis).
std::vector<Containment> locate_points(const PreparedFrame& frame, const Eigen::Isometry3d& T_radar_lidar);

}  // namespace liraco
