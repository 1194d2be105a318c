#include "liraco/search/secondary_search.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace liraco {

std::vector<double> secondary_grid(const std::string& range_and_step, double centre) {
  const auto colon = range_and_step.find(':');
  double range = 0.0, step = 0.0;
  try {
    if (colon == std::string::npos) throw std::invalid_argument("");
    range = std::stod(range_and_step.substr(0, colon));
    step = std::stod(range_and_step.substr(colon + 1));
  } catch (const std::exception&) {
    throw std::invalid_argument("'" + range_and_step + "' must be RANGE:STEP, e.g. 40:5");
  }
  if (!(range > 0.0) || !(step > 0.0) || range / step > 200.0)
    throw std::invalid_argument("'" + range_and_step +
                                "': RANGE and STEP must be positive, at most 200 steps each side");
  std::vector<double> values;
  const int half = static_cast<int>(std::floor(range / step + 1e-9));
  for (int k = -half; k <= half; ++k) values.push_back(centre + k * step);
  return values;
}

SecondaryCurve search_secondary(const std::string& name, const std::vector<double>& values,
                                const std::function<const ExtrinsicObjective&(double)>& cost_at,
                                const MountRotation& mount, const Xi& start,
                                const CalibrationOptions& options) {
  SecondaryCurve curve;
  curve.name = name;
  curve.values = values;
  const auto [lower, upper] = bounds_around(start, options);
  for (double value : values) {
    const LocalResult local = refine_locally(cost_at(value), mount, start, lower, upper, options);
    curve.objectives.push_back(local.objective);
    curve.xis.push_back(local.xi);
  }
  const std::size_t best = static_cast<std::size_t>(
      std::max_element(curve.objectives.begin(), curve.objectives.end()) - curve.objectives.begin());
  curve.estimate = values[best];
  curve.xi = curve.xis[best];
  if (best > 0 && best + 1 < values.size()) {  // the vertex of the parabola through three samples
    const double f0 = curve.objectives[best - 1], f1 = curve.objectives[best],
                 f2 = curve.objectives[best + 1];
    const double denominator = f0 - 2.0 * f1 + f2;
    if (denominator < 0.0) {
      const double shift = 0.5 * (f0 - f2) / denominator;
      curve.estimate = values[best] + std::clamp(shift, -0.5, 0.5) * (values[best + 1] - values[best]);
    }
  }
  return curve;
}

}  // namespace liraco
