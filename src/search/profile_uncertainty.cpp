#include "liraco/search/profile_uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "liraco/search/uncertainty.hpp"

namespace liraco {
namespace {

// The best objective with parameter k held at xi[k] + offset, the other free ones refined from
// `warm` (the previous step's solution on this side: the profile follows a ridge as it bends).
double profile_point(const ExtrinsicObjective& cost, const MountRotation& mount, const Xi& xi, Xi& warm, int k,
                     double offset, const CalibrationOptions& calibration, const ProfileOptions& options,
                     ProfileResult& result) {
  CalibrationOptions local = calibration;
  local.locked[static_cast<std::size_t>(k)] = true;
  local.max_evaluations = options.evaluations_per_point;
  local.refinement_rounds = 2;
  local.initial_step_deg = 0.5 * calibration.initial_step_deg;
  local.initial_step_m = 0.5 * calibration.initial_step_m;
  Xi start = warm;
  start[k] = xi[k] + offset;
  Xi lower, upper;  // the calibration's bounds around both the optimum and the start
  for (int i = 0; i < 6; ++i) {
    const double bound = xi_param_is_angle(i) ? calibration.bound_deg : calibration.bound_m;
    lower[i] = std::min(xi[i], start[i]) - bound;
    upper[i] = std::max(xi[i], start[i]) + bound;
  }
  const LocalResult refined = refine_locally(cost, mount, start, lower, upper, local);
  warm = refined.xi;
  result.evaluations += refined.evaluations;
  if (refined.objective > result.better_objective) {
    result.better_objective = refined.objective;
    result.better_xi = refined.xi;
  }
  return refined.objective;
}

// Where the profile crosses the floor between an offset within the tolerance (drop_within below
// the peak) and the next one beyond it (drop_beyond): the square root of the drop is linear in the
// offset near a quadratic peak, so the crossing is interpolated there -- exact for a quadratic
// profile, where halfway between the steps was off by up to half a step (a first step already
// beyond the floor gave half of it, however steep the profile).
double floor_crossing(double within, double drop_within, double beyond, double drop_beyond, double drop_at_floor) {
  const double a = std::sqrt(std::max(drop_within, 0.0));
  const double b = std::sqrt(drop_beyond);
  const double f = std::sqrt(drop_at_floor);
  if (!(b > a)) return beyond;
  return within + (beyond - within) * std::clamp((f - a) / (b - a), 0.0, 1.0);
}

// One side of an interval (direction +-1): the offset where the profile leaves the tolerance.
double profile_side(const std::function<double(double)>& best_at, double first_step, double growth, double direction,
                    double peak, double floor, int steps, bool& open) {
  double last_within = 0.0, drop_within = 0.0, reach = 0.0;
  int i = 0;
  for (double step = first_step; i < steps; ++i, step *= growth) {
    const double value = best_at(direction * step);
    if (value < floor) {
      reach = floor_crossing(last_within, drop_within, step, peak - value, peak - floor);
      break;
    }
    last_within = step;
    drop_within = peak - value;
  }
  if (i == steps) {
    open = true;
    return direction * last_within;
  }
  // A separate basin as good: probed past the first failure at every other step and the last.
  for (int far = i + 2; far < steps + 1; far += 2) {
    const int probe = std::min(far, steps - 1);
    const double step = first_step * std::pow(growth, probe);
    if (best_at(direction * step) >= floor) reach = step;
    if (probe == steps - 1) break;
  }
  return direction * reach;
}

}  // namespace

ProfileInterval profile_interval(const std::function<double(double)>& best_at, double first_step, double peak,
                                 double floor, int steps, double growth) {
  ProfileInterval interval;
  interval.lower_offset = profile_side(best_at, first_step, growth, -1.0, peak, floor, steps, interval.open_lower);
  interval.upper_offset = profile_side(best_at, first_step, growth, +1.0, peak, floor, steps, interval.open_upper);
  return interval;
}

ProfileOptions profile_options_for(const Uncertainty& curvature, double peak) {
  ProfileOptions options;
  const double share = std::abs(peak) > 0.0 ? curvature.roughness / std::abs(peak) : 0.025;
  options.tolerance = std::clamp(2.0 * share, 0.01, 0.05);
  return options;
}

ProfileResult profile_intervals(const ExtrinsicObjective& cost, const MountRotation& mount, const Xi& xi,
                                double peak, const CalibrationOptions& calibration,
                                const ProfileOptions& options, const TaskFarm& farm) {
  const std::vector<int> free = free_parameters(calibration.locked);
  const double floor = peak - options.tolerance * std::abs(peak);
  // One parameter's profile as a task: its interval (offsets, open ends), evaluations and the
  // best point it passed (beginning at the peak, so only a better one counts).
  const auto profiles = map_tasks(farm, free.size(), [&](std::size_t task) {
    const int k = free[task];
    ProfileResult own;
    own.better_objective = peak;
    Xi warm = xi;
    double side = 0.0;
    const auto best_at = [&](double offset) {
      if (offset * side <= 0.0) warm = xi;  // a new side starts from the optimum
      side = offset;
      return profile_point(cost, mount, xi, warm, k, offset, calibration, options, own);
    };
    const double first = xi_param_is_angle(k) ? options.first_step_deg : options.first_step_m;
    const ProfileInterval interval = profile_interval(best_at, first, peak, floor, options.steps, options.growth);
    std::vector<double> out{interval.lower_offset, interval.upper_offset, interval.open_lower ? 1.0 : 0.0,
                            interval.open_upper ? 1.0 : 0.0, static_cast<double>(own.evaluations), own.better_objective};
    out.insert(out.end(), own.better_xi.begin(), own.better_xi.end());
    return out;
  });
  ProfileResult result;
  result.tolerance = options.tolerance;
  result.better_objective = peak;
  // In parameter order, a strictly better point replacing the one before: what one pass over
  // the parameters in turn keeps.
  for (std::size_t task = 0; task < free.size(); ++task) {
    const std::vector<double>& p = profiles[task];
    ProfileInterval& interval = result.interval[static_cast<std::size_t>(free[task])];
    interval = {p.at(0), p.at(1), p.at(2) != 0.0, p.at(3) != 0.0};
    result.evaluations += static_cast<int>(p.at(4));
    if (p.at(5) > result.better_objective) {
      result.better_objective = p[5];
      std::copy(p.begin() + 6, p.begin() + 12, result.better_xi.begin());
    }
  }
  result.found_better = result.better_objective > peak;
  return result;
}

}  // namespace liraco
