#include "liraco/search/reported_uncertainty.hpp"

#include <algorithm>
#include <cmath>

namespace liraco {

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
  for (std::size_t i = 0; i < curvature.parameters.size(); ++i) {
    const int k = curvature.parameters[i];
    out.curvature_sigma[k] = curvature.sigma[i];
    if (profile) out.profile_half_width[k] = profile->interval[k].half_width();
    out.resampling_sigma[k] = curvature.data_sigma.empty() ? curvature.sigma[i] : curvature.data_sigma[i];
    if (model_sigma) out.model_sigma[k] = (*model_sigma)[k];
    const bool few_sweeps = curvature.data_sigma.empty() || curvature.sweeps < static_cast<int>(kMinSweepUnits);
    out.sigma[k] = std::max({std::hypot(out.resampling_sigma[k], out.model_sigma[k]), out.start_spread[k],
                             few_sweeps ? out.profile_half_width[k] : 0.0});
    out.poorly_constrained[k] =
        out.sigma[k] > (xi_param_is_angle(k) ? thresholds.sigma_deg : thresholds.sigma_m);
  }
  return out;
}

}  // namespace liraco
