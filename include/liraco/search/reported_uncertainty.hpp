#pragma once
// The uncertainty calibrate reports, per parameter:
//
//   sigma = max( sqrt(resampling^2 + model^2), start_spread [, profile_half_width] )
//
//   resampling    the estimate's spread over resampled sweeps (uncertainty.hpp: the sandwich over
//                 sweeps, t-scaled for few of them); the curvature sigma when there is one sweep only
//   model         the spread of the optima of alternative sensor models (model_spread.hpp): the bias
//                 no resampling of the same data shows; 0 when not computed
//   start_spread  half the range of the multi-start optima within `tolerance` of the best: what a
//                 user sees on rerunning from another guess where the cost has near-equal maxima
//
//   profile_half_width  only when the resampling cannot vouch for the others (profile_joins_sigma):
//                 with fewer than kMinSweepUnits sweeps, where it leaves some free parameter
//                 unbounded -- the local analysis then sits at an arbitrary point of a flat
//                 direction, along which the others can move (on a one-sweep open road t_y was
//                 0.31 m off with a resampling sigma of 0.026 m and roll and t_z unbounded); or
//                 where no resampling could be formed
//
// A parameter is POORLY CONSTRAINED exactly when its sigma exceeds the threshold. The curvature
// sigma (the cost's drop by its own roughness) and, where it does not join, the profile half-width
// (how far a parameter moves before the objective drops by the profile tolerance) are reported
// beside it; they say
// how flat the cost is, in objective units, not how far the estimate is from the truth, and on
// simulated and real rigs they overstated yaw / t_x / t_y errors 20-80 fold (docs/accuracy.md).
#include <array>
#include <vector>

#include "liraco/search/calibration.hpp"
#include "liraco/search/profile_uncertainty.hpp"
#include "liraco/search/uncertainty.hpp"

namespace liraco {

// Which term of the maximum sets a parameter's sigma: what would narrow it.
enum class SigmaSource {
  kLocked,          // not estimated
  kData,            // resampling: more (or more varied) data narrows it
  kSensorModel,     // the sensor-model variants disagree: a bias more data of this kind keeps
  kDistinctOptima,  // near-equal optima from different starts
  kFlatObjective,   // the profile (profile_joins_sigma): the objective barely changes along it
};
const char* sigma_source_name(SigmaSource source);

// Whether the profile half-width joins sigma: no resampling sigma, or fewer than
// kMinSweepUnits sweeps and some free parameter's resampling sigma unbounded.
bool profile_joins_sigma(const Uncertainty& curvature);

struct ReportedUncertainty {
  std::array<double, 6> sigma{};  // per xi entry; 0 for locked ones, inf: unbounded
  std::array<double, 6> curvature_sigma{};
  std::array<double, 6> resampling_sigma{};    // inf: unbounded (a flat direction)
  std::array<double, 6> model_sigma{};
  std::array<double, 6> start_spread{};        // half the range of near-optimal start optima
  std::array<double, 6> profile_half_width{};  // profile_uncertainty.hpp; 0 when not computed
  std::array<bool, 6> poorly_constrained{};
  std::array<SigmaSource, 6> limited_by{};  // kLocked for locked ones
  int near_optimal_starts = 0;  // starts within `tolerance` of the best, the best included
  double tolerance = 0.0;
  double profile_tolerance = 0.0;  // the profile's, 0 when not computed
};

// `tolerance`: a start counts as near-optimal when its objective is within this share of the
// best (default 3%, the cost's typical roughness between neighbouring maxima on real data).
// `profile` (may be null) adds the profile intervals' half-widths to the maximum.
// `model_sigma` (may be null): the model spread's per-parameter sigma.
ReportedUncertainty report_uncertainty(const CalibrationResult& result, const Uncertainty& curvature,
                                       const ProfileResult* profile = nullptr,
                                       const std::array<double, 6>* model_sigma = nullptr,
                                       const ConstraintThresholds& thresholds = {}, double tolerance = 0.03);

}  // namespace liraco
