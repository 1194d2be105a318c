#include "liraco/search/profile_uncertainty.hpp"

#include <algorithm>
#include <cmath>

#include "liraco/search/uncertainty.hpp"

namespace liraco {
namespace {

// The best objective with parameter k held at xi[k] + offset, the other free ones refined.
double profile_point(const CostFunction& cost, const MountRotation& mount, const Xi& xi, int k, double offset,
                     const CalibrationOptions& calibration, const ProfileOptions& options,
                     ProfileResult& result) {
  CalibrationOptions local = calibration;
  local.locked[static_cast<std::size_t>(k)] = true;
  local.max_evaluations = options.evaluations_per_point;
  local.refinement_rounds = 2;
  local.initial_step_deg = 0.5 * calibration.initial_step_deg;
  local.initial_step_m = 0.5 * calibration.initial_step_m;
  Xi start = xi;
  start[k] += offset;
  Xi lower = start, upper = start;
  for (int i = 0; i < 6; ++i) {
    const double bound = xi_param_is_angle(i) ? calibration.bound_deg : calibration.bound_m;
    lower[i] -= bound;
    upper[i] += bound;
  }
  const LocalResult refined = refine_locally(cost, mount, start, lower, upper, local);
  result.evaluations += refined.evaluations;
  if (refined.objective > result.better_objective) {
    result.better_objective = refined.objective;
    result.better_xi = refined.xi;
    result.found_better = true;
  }
  return refined.objective;
}

// One side of parameter k's interval: the offset (signed) where the profile leaves the tolerance.
double profile_side(const CostFunction& cost, const MountRotation& mount, const Xi& xi, int k,
                    double direction, double floor, const CalibrationOptions& calibration,
                    const ProfileOptions& options, ProfileResult& result, bool& open) {
  double step = xi_param_is_angle(k) ? options.first_step_deg : options.first_step_m;
  double last_within = 0.0;
  for (int i = 0; i < options.steps; ++i, step *= 2.0) {
    if (profile_point(cost, mount, xi, k, direction * step, calibration, options, result) < floor)
      return direction * 0.5 * (last_within + step);
    last_within = step;
  }
  open = true;
  return direction * last_within;
}

}  // namespace

ProfileOptions profile_options_for(const Uncertainty& curvature, double peak) {
  ProfileOptions options;
  const double share = std::abs(peak) > 0.0 ? curvature.roughness / std::abs(peak) : 0.025;
  options.tolerance = std::clamp(2.0 * share, 0.01, 0.05);
  return options;
}

ProfileResult profile_intervals(const CostFunction& cost, const MountRotation& mount, const Xi& xi,
                                double peak, const CalibrationOptions& calibration,
                                const ProfileOptions& options) {
  ProfileResult result;
  result.tolerance = options.tolerance;
  result.better_objective = peak;
  const double floor = peak - options.tolerance * std::abs(peak);
  for (int k = 0; k < 6; ++k) {
    if (calibration.locked[static_cast<std::size_t>(k)]) continue;
    ProfileInterval& interval = result.interval[static_cast<std::size_t>(k)];
    interval.lower_offset =
        profile_side(cost, mount, xi, k, -1.0, floor, calibration, options, result, interval.open_lower);
    interval.upper_offset =
        profile_side(cost, mount, xi, k, +1.0, floor, calibration, options, result, interval.open_upper);
  }
  result.found_better = result.better_objective > peak;
  return result;
}

}  // namespace liraco
