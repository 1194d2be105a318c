#include "liraco/search/calibration.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "liraco/util/seeded_random.hpp"

namespace liraco {
namespace {

nlopt::algorithm algorithm_from_name(const std::string& name) {
  if (name == "bobyqa") return nlopt::LN_BOBYQA;
  if (name == "sbplx") return nlopt::LN_SBPLX;
  if (name == "neldermead") return nlopt::LN_NELDERMEAD;
  if (name == "cobyla") return nlopt::LN_COBYLA;
  throw std::invalid_argument("unknown algorithm '" + name + "' (expected bobyqa, sbplx, neldermead or cobyla)");
}

const char* status_name(nlopt::result result) {
  switch (result) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval reached";
    case nlopt::MAXTIME_REACHED: return "maxtime reached";
    default: return "failure";
  }
}

// The free parameters as NLopt's vector; the locked ones stay at their values in `full`.
struct FreeParameters {
  Xi full{};
  std::vector<int> free;
  Xi expand(const std::vector<double>& x) const {
    Xi xi = full;
    for (std::size_t k = 0; k < free.size(); ++k) xi[free[k]] = x[k];
    return xi;
  }
};

struct NloptObjective {
  const ExtrinsicObjective* cost;
  Objective maximised;
  const MountRotation* mount;
  FreeParameters parameters;
  int evaluations = 0;
  double best = -1e300;
  std::vector<double> best_x;
};

double negative_cost(const std::vector<double>& x, std::vector<double>& gradient, void* data) {
  (void)gradient;  // derivative-free algorithms only
  auto* objective = static_cast<NloptObjective*>(data);
  ++objective->evaluations;
  const double value =
      objective->cost->objective_as(T_from_xi(objective->parameters.expand(x), *objective->mount), objective->maximised);
  if (value > objective->best) {
    objective->best = value;
    objective->best_x = x;
  }
  return -value;
}

std::vector<double> pick(const Xi& xi, const std::vector<int>& free) {
  std::vector<double> out;
  for (int i : free) out.push_back(xi[i]);
  return out;
}

}  // namespace

void CalibrationOptions::validate() const {
  algorithm_from_name(algorithm);
  if (!(bound_deg > 0.0) || !(bound_m > 0.0)) throw std::invalid_argument("bounds must be positive");
  if (!(initial_step_deg > 0.0) || !(initial_step_m > 0.0)) throw std::invalid_argument("initial steps must be positive");
  if (max_evaluations < 1 || max_evaluations > 1000000)
    throw std::invalid_argument("the evaluation budget per start must be 1 to 1000000");
  if (random_starts < 0 || random_starts > 1000) throw std::invalid_argument("the number of random starts must be 0 to 1000");
  if (!std::isfinite(bound_deg) || !std::isfinite(bound_m) || bound_deg > 180.0 || bound_m > 100.0)
    throw std::invalid_argument("bounds must be at most 180 deg and 100 m");
  if (polish_rounds < 0 || polish_rounds > 100 || !(polish_step_deg > 0.0) || !(polish_step_m > 0.0))
    throw std::invalid_argument("--polish-rounds must not be negative and the polish steps must be positive");
  if (random_starts > 0 && (start_spread_deg > bound_deg || start_spread_m > bound_m))
    throw std::invalid_argument("random starts must lie inside the bounds (spread <= bound)");
  if (std::all_of(locked.begin(), locked.end(), [](bool b) { return b; }))
    throw std::invalid_argument("all six parameters are locked: nothing to calibrate");
}

Xi random_offset(SeededRandom& random, double spread_deg, double spread_m, const std::array<bool, 6>& locked) {
  Xi offset{};
  for (int i = 0; i < 6; ++i) {
    const double spread = xi_param_is_angle(i) ? spread_deg : spread_m;
    const double value = random.uniform(-spread, spread);
    offset[i] = locked[i] ? 0.0 : value;
  }
  return offset;
}

std::array<bool, 6> parse_locked_parameters(const std::string& text) {
  std::array<bool, 6> locked{};
  std::stringstream stream(text);
  std::string name;
  while (std::getline(stream, name, ',')) {
    if (name.empty()) continue;
    const int index = xi_param_from_name(name);
    if (index < 0) throw std::invalid_argument("--lock: unknown parameter '" + name + "' (roll pitch yaw x y z)");
    locked[static_cast<std::size_t>(index)] = true;
  }
  return locked;
}

namespace {

// One NLopt run from `x` (free parameters); returns the status. `objective` keeps the best.
std::string run_nlopt(NloptObjective& objective, std::vector<double>& x, const Xi& lower, const Xi& upper,
                      const CalibrationOptions& options, double step_scale, int budget) {
  const std::vector<int>& free = objective.parameters.free;
  nlopt::opt optimiser(algorithm_from_name(options.algorithm), static_cast<unsigned>(free.size()));
  optimiser.set_lower_bounds(pick(lower, free));
  optimiser.set_upper_bounds(pick(upper, free));
  std::vector<double> step, xtol;
  for (std::size_t k = 0; k < free.size(); ++k) {
    const bool angle = xi_param_is_angle(free[k]);
    // NLopt wants the start inside the bounds and steps no wider than half the box.
    x[k] = std::clamp(x[k], lower[free[k]], upper[free[k]]);
    const double half_width = 0.5 * (upper[free[k]] - lower[free[k]]);
    step.push_back(std::min(step_scale * (angle ? options.initial_step_deg : options.initial_step_m), half_width));
    xtol.push_back(angle ? options.xtol_deg : options.xtol_m);
  }
  optimiser.set_initial_step(step);
  optimiser.set_xtol_abs(xtol);
  optimiser.set_maxeval(budget);
  optimiser.set_min_objective(negative_cost, &objective);
  double minimum = 0.0;
  try {
    return status_name(optimiser.optimize(x, minimum));
  } catch (const nlopt::roundoff_limited&) {
    return "roundoff limited";
  } catch (const nlopt::forced_stop&) {
    return "forced stop";
  } catch (const std::exception& error) {  // NLopt's invalid_argument and runtime_error alike
    return std::string("failure: ") + error.what();
  }
}

LocalResult refine_objective(const ExtrinsicObjective& cost, Objective maximised, const MountRotation& mount, const Xi& start,
                             const Xi& lower, const Xi& upper, const CalibrationOptions& options) {
  NloptObjective objective{&cost, maximised, &mount, {start, free_parameters(options.locked)}, 0, -1e300, {}};
  LocalResult result;
  result.start = start;
  std::vector<double> dummy;
  result.objective_start = -negative_cost(pick(start, objective.parameters.free), dummy, &objective);
  // The cost is piecewise constant at small scales, so one run can stall on a plateau: rerun
  // from the best point with halving initial steps while it still improves.
  double step_scale = 1.0;
  for (int round = 0; round < options.refinement_rounds; ++round) {
    const int budget = options.max_evaluations - objective.evaluations;
    if (budget < 2 * static_cast<int>(objective.parameters.free.size()) + 2) break;
    const double before = objective.best;
    std::vector<double> x = objective.best_x;
    result.nlopt_status = run_nlopt(objective, x, lower, upper, options, step_scale, budget);
    if (round > 0 && objective.best <= before) break;
    step_scale *= 0.5;
  }
  result.xi = objective.parameters.expand(objective.best_x);
  result.objective = objective.best;
  result.evaluations = objective.evaluations;
  return result;
}

// Basin hopping around the best optimum: the configured objective climbed directly from the best
// moved one polish step down and up each free parameter in turn; the first better end becomes the
// best and the next round starts from it. Coverage's optima near the truth lie along ridges (roll
// against t_z on a street) with small bumps a single climb stops at.
void polish(const ExtrinsicObjective& cost, const MountRotation& mount, const Xi& lower, const Xi& upper,
            const CalibrationOptions& options, CalibrationResult& result) {
  CalibrationOptions direct = options;
  direct.phi_stage = false;
  direct.initial_step_deg = 0.5 * options.polish_step_deg;
  direct.initial_step_m = 0.5 * options.polish_step_m;
  for (int round = 0; round < options.polish_rounds; ++round) {
    const LocalResult best = result.starts[result.best_start];
    bool improved = false;
    for (int i = 0; i < 6 && !improved; ++i) {
      if (options.locked[i]) continue;
      for (double sign : {-1.0, 1.0}) {
        Xi start = best.xi;
        start[i] += sign * (xi_param_is_angle(i) ? options.polish_step_deg : options.polish_step_m);
        LocalResult hop = refine_objective(cost, cost.options().objective, mount, start, lower, upper, direct);
        hop.nlopt_status = "polish: " + hop.nlopt_status;
        result.evaluations += hop.evaluations;
        result.starts.push_back(hop);
        if (hop.objective > result.starts[result.best_start].objective) {
          result.best_start = result.starts.size() - 1;
          improved = true;
          break;
        }
      }
    }
    if (!improved) break;
  }
}

}  // namespace

LocalResult refine_locally(const ExtrinsicObjective& cost, const MountRotation& mount, const Xi& start,
                           const Xi& lower, const Xi& upper, const CalibrationOptions& options) {
  const Objective target = cost.options().objective;
  if (!options.phi_stage || target == Objective::kPhi) return refine_objective(cost, target, mount, start, lower, upper, options);
  const LocalResult first = refine_objective(cost, Objective::kPhi, mount, start, lower, upper, options);
  LocalResult result = refine_objective(cost, target, mount, first.xi, lower, upper, options);
  result.start = start;
  result.objective_start = cost.objective(T_from_xi(start, mount));
  result.evaluations += first.evaluations + 1;
  return result;
}

XiBox bounds_around(const Xi& centre, const CalibrationOptions& options) {
  XiBox box{centre, centre};
  for (int i = 0; i < 6; ++i) {
    const double bound = xi_param_is_angle(i) ? options.bound_deg : options.bound_m;
    box.lower[i] -= bound;
    box.upper[i] += bound;
  }
  return box;
}

CalibrationResult calibrate(const ExtrinsicObjective& cost, const MountRotation& mount, const Xi& initial_xi,
                            const CalibrationOptions& options) {
  options.validate();
  const auto [lower, upper] = bounds_around(initial_xi, options);
  std::vector<Xi> starts = {initial_xi};
  SeededRandom random(options.seed);
  for (int s = 0; s < options.random_starts; ++s) {
    const Xi offset = random_offset(random, options.start_spread_deg, options.start_spread_m, options.locked);
    Xi start = initial_xi;
    for (int i = 0; i < 6; ++i) start[i] += offset[i];
    starts.push_back(start);
  }
  CalibrationResult result;
  result.initial_xi = initial_xi;
  for (const Xi& start : starts) {
    result.starts.push_back(refine_locally(cost, mount, start, lower, upper, options));
    result.evaluations += result.starts.back().evaluations;
  }
  result.objective_initial = result.starts.front().objective_start;
  for (std::size_t s = 0; s < result.starts.size(); ++s)
    if (result.starts[s].objective > result.starts[result.best_start].objective) result.best_start = s;
  if (options.polish_rounds > 0 && cost.options().objective != Objective::kPhi) polish(cost, mount, lower, upper, options, result);
  result.xi = result.starts[result.best_start].xi;
  result.objective = result.starts[result.best_start].objective;
  return result;
}

}  // namespace liraco
