#include "liraco/cost/objective.hpp"

#include <cmath>
#include <stdexcept>

namespace liraco {

Objective objective_from_name(const std::string& name) {
  if (name == "phi") return Objective::kPhi;
  if (name == "normalised") return Objective::kNormalised;
  if (name == "coverage") return Objective::kCoverage;
  throw std::invalid_argument("unknown objective '" + name + "' (expected phi, normalised or coverage)");
}

const char* objective_name(Objective objective) {
  switch (objective) {
    case Objective::kPhi:
      return "phi";
    case Objective::kNormalised:
      return "normalised";
    case Objective::kCoverage:
      return "coverage";
  }
  return "?";
}

void CoverageOptions::validate() const {
  if (!(saturation_weight > 0.0) || !std::isfinite(saturation_weight))
    throw std::invalid_argument("--coverage-saturation must be a positive number");
  if (!(false_alarm_weight >= 0.0) || !std::isfinite(false_alarm_weight))
    throw std::invalid_argument("--false-alarm-weight must be a non-negative number");
}

}  // namespace liraco
