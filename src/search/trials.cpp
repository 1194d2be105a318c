#include "liraco/search/trials.hpp"

#include <cmath>
#include <functional>

#include "liraco/util/seeded_random.hpp"

namespace liraco {

int TrialsResult::successes() const {
  int n = 0;
  for (bool s : success) n += s ? 1 : 0;
  return n;
}

TrialsResult run_trials(const CostFunction& cost, const MountRotation& mount, const Xi& reference,
                        const TrialsOptions& options, const std::function<void(int, int)>& progress) {
  TrialsResult result;
  SeededRandom random(options.seed);
  for (int trial = 0; trial < options.trials; ++trial) {
    Xi start = reference;
    for (int k = 0; k < 6; ++k) {
      const double spread = xi_param_is_angle(k) ? options.spread_deg : options.spread_m;
      const double offset = random.uniform(-spread, spread);
      if (!options.calibration.locked[k]) start[k] += offset;
    }
    CalibrationOptions calibration = options.calibration;
    calibration.seed = options.seed * 1000003ULL + static_cast<std::uint64_t>(trial);
    const CalibrationResult one = calibrate(cost, mount, start, calibration);
    result.starts.push_back(start);
    result.ends.push_back(one.xi);
    result.objective_start.push_back(one.objective_initial);
    result.objective_end.push_back(one.objective);
    result.evaluations.push_back(one.evaluations);
    bool ok = true;
    for (int k = 0; k < 6; ++k)
      ok = ok && (options.calibration.locked[k] || std::abs(one.xi[k] - reference[k]) <= options.success_tolerance[k]);
    result.success.push_back(ok);
    if (progress) progress(trial + 1, options.trials);
  }
  const double n = static_cast<double>(result.ends.size());
  for (int k = 0; k < 6 && n > 0; ++k) {
    double sum = 0.0, sum2 = 0.0;
    for (const Xi& end : result.ends) {
      const double e = end[k] - reference[k];
      sum += e;
      sum2 += e * e;
    }
    result.mean_error[k] = sum / n;
    result.std_error[k] = std::sqrt(std::max(0.0, sum2 / n - result.mean_error[k] * result.mean_error[k]));
  }
  return result;
}

}  // namespace liraco
