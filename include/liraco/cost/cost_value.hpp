#pragma once
// What the cost is configured with and the sums one evaluation returns; every objective the
// engine offers is a function of these sums (CostValue::objective).
#include <cstdint>
#include <vector>

#include "liraco/cost/cell_coverage.hpp"
#include "liraco/cost/objective.hpp"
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

// Each frame's linearised share of the total objective around `total` (the value at a reference
// pose): phi and coverage are sums over frames, so a frame's share is its own objective; the
// normalised cost N / D is not, and frame k's share is (n_k - F d_k) / D with F = N / D and D
// taken at the reference -- the shares' gradients then sum to the objective's gradient there.
std::vector<double> frame_shares(const std::vector<CostValue>& per_frame, const CostValue& total, const CostOptions& options);

}  // namespace liraco
