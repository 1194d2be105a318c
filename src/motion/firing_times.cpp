#include "liraco/motion/firing_times.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace liraco {

FiringTimes pack_firing_times(const std::vector<float>& times_s) {
  FiringTimes packed;
  if (times_s.empty()) return packed;
  if (!std::all_of(times_s.begin(), times_s.end(), [](float t) { return std::isfinite(t); }))
    throw std::invalid_argument("firing times: a time that is not finite");
  const auto [earliest, latest] = std::minmax_element(times_s.begin(), times_s.end());
  packed.first_s = *earliest;
  packed.step_s = (static_cast<double>(*latest) - packed.first_s) / kFiringTimeSteps;
  packed.ticks.reserve(times_s.size());
  for (const float t : times_s) {
    const double steps = packed.step_s > 0.0 ? (t - packed.first_s) / packed.step_s : 0.0;
    packed.ticks.push_back(static_cast<std::uint16_t>(std::clamp(std::round(steps), 0.0, kFiringTimeSteps)));
  }
  return packed;
}

}  // namespace liraco
