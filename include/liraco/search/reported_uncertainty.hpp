#pragma once
// The uncertainty calibrate reports: the largest of what the cost's local curvature says
// (uncertainty.hpp), how far apart the equally good answers of the multi-start lie, and how far
// a parameter moves along its profile before the cost drops 3% (profile_uncertainty.hpp).
//
// Why both: on a 32-beam LiDAR the cost of roll, pitch and t_z is not one smooth peak but a
// rough plateau of many near-equal maxima; the curvature at the best one sees a narrow peak,
// while the starts end metres and degrees apart at costs within a few percent of each other.
// That scatter is what a user would see on rerunning from another guess, so it is reported.
#include <array>
#include <vector>

#include "liraco/search/calibration.hpp"
#include "liraco/search/profile_uncertainty.hpp"
#include "liraco/search/uncertainty.hpp"

namespace liraco {

struct ReportedUncertainty {
  std::array<double, 6> sigma{};  // per xi entry; 0 for locked ones, inf: unbounded
  std::array<double, 6> curvature_sigma{};
  std::array<double, 6> start_spread{};        // half the range of near-optimal start optima
  std::array<double, 6> profile_half_width{};  // profile_uncertainty.hpp; 0 when not computed
  std::array<bool, 6> poorly_constrained{};
  int near_optimal_starts = 0;  // starts within `tolerance` of the best, the best included
  double tolerance = 0.0;
  double profile_tolerance = 0.0;  // the profile's, 0 when not computed
};

// `tolerance`: a start counts as near-optimal when its objective is within this share of the
// best (default 3%, the cost's typical roughness between neighbouring maxima on real data).
// `profile` (may be null) adds the profile intervals' half-widths to the maximum.
ReportedUncertainty report_uncertainty(const CalibrationResult& result, const Uncertainty& curvature,
                                       const ProfileResult* profile = nullptr,
                                       const ConstraintThresholds& thresholds = {}, double tolerance = 0.03);

}  // namespace liraco
