#include "liraco/cost/cell_coverage.hpp"

#include <cmath>

namespace liraco {

void CellCoverage::reset(std::size_t cells) {
  if (sum_.size() != cells) sum_.assign(cells, 0.0);
  touched_.clear();
}

double saturated_coverage(double weight_sum, double saturation_weight) {
  return 1.0 - std::exp(-weight_sum / saturation_weight);
}

}  // namespace liraco
