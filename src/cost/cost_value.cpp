#include "liraco/cost/cost_value.hpp"

namespace liraco {

void CostValue::add(const CostValue& other) {
  phi += other.phi;
  band_weight += other.band_weight;
  contained_points += other.contained_points;
  band_points += other.band_points;
  coverage_sums.occupied += other.coverage_sums.occupied;
  coverage_sums.empty += other.coverage_sums.empty;
}

double CostValue::objective(const CostOptions& options) const {
  switch (options.objective) {
    case Objective::kPhi:
      return phi;
    case Objective::kNormalised:
      return normalised();
    case Objective::kCoverage:
      return coverage(options.coverage);
  }
  return phi;
}

std::vector<double> frame_shares(const std::vector<CostValue>& per_frame, const CostValue& total, const CostOptions& options) {
  std::vector<double> shares;
  shares.reserve(per_frame.size());
  const double F = total.normalised(), D = total.band_weight;
  for (const CostValue& value : per_frame)
    shares.push_back(options.objective != Objective::kNormalised ? value.objective(options)
                     : D > 0.0                                   ? (value.phi - F * value.band_weight) / D
                                                                 : 0.0);
  return shares;
}

}  // namespace liraco
