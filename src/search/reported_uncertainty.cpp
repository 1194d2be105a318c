#include "liraco/search/reported_uncertainty.hpp"

#include <algorithm>
#include <cmath>

namespace liraco {

const char* sigma_source_name(SigmaSource source) {
  switch (source) {
    case SigmaSource::kLocked:
      return "locked";
    case SigmaSource::kData:
      return "data";
    case SigmaSource::kSensorModel:
      return "sensor model";
    case SigmaSource::kDistinctOptima:
      return "distinct optima";
    case SigmaSource::kFlatObjective:
      return "flat objective";
  }
  return "locked";
}

bool profile_joins_sigma(const Uncertainty& curvature) {
  if (curvature.data_sigma.empty()) return true;
  if (curvature.sweeps >= static_cast<int>(kMinSweepUnits)) return false;
  return std::any_of(curvature.data_sigma.begin(), curvature.data_sigma.end(),
                     [](double sigma) { return !std::isfinite(sigma); });
}

ReportedUncertainty report_uncertainty(const CalibrationResult& result, const Uncertainty& curvature,
                                       const ProfileResult* profile, const std::array<double, 6>* model_sigma,
                                       const ConstraintThresholds& thresholds, double tolerance) {
  ReportedUncertainty out;
  out.tolerance = tolerance;
  out.profile_tolerance = profile ? profile->tolerance : 0.0;
  std::array<double, 6> lowest = result.xi, highest = result.xi;
  const double floor = result.objective - tolerance * std::abs(result.objective);
  for (const LocalResult& start : result.starts) {
    if (start.objective < floor) continue;
    ++out.near_optimal_starts;
    for (int k = 0; k < 6; ++k) {
      lowest[k] = std::min(lowest[k], start.xi[k]);
      highest[k] = std::max(highest[k], start.xi[k]);
    }
  }
  for (int k = 0; k < 6; ++k) out.start_spread[k] = 0.5 * (highest[k] - lowest[k]);
  const bool profile_joins = profile_joins_sigma(curvature);
  for (std::size_t i = 0; i < curvature.parameters.size(); ++i) {
    const int k = curvature.parameters[i];
    out.curvature_sigma[k] = curvature.sigma[i];
    if (profile) out.profile_half_width[k] = profile->interval[k].half_width();
    out.resampling_sigma[k] = curvature.data_sigma.empty() ? curvature.sigma[i] : curvature.data_sigma[i];
    if (model_sigma) out.model_sigma[k] = (*model_sigma)[k];
    const double combined = std::hypot(out.resampling_sigma[k], out.model_sigma[k]);
    const double profile_term = profile_joins ? out.profile_half_width[k] : 0.0;
    out.sigma[k] = std::max({combined, out.start_spread[k], profile_term});
    // The term the maximum took (the combined one named by its larger part).
    out.limited_by[k] = out.sigma[k] == profile_term && profile_term > combined ? SigmaSource::kFlatObjective
                        : out.sigma[k] == out.start_spread[k] && out.start_spread[k] > combined
                            ? SigmaSource::kDistinctOptima
                        : out.model_sigma[k] > out.resampling_sigma[k] ? SigmaSource::kSensorModel
                                                                       : SigmaSource::kData;
    out.poorly_constrained[k] =
        out.sigma[k] > (xi_param_is_angle(k) ? thresholds.sigma_deg : thresholds.sigma_m);
  }
  return out;
}

}  // namespace liraco
