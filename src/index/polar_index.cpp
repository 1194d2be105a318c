#include "liraco/index/polar_index.hpp"

#include <stdexcept>

namespace liraco {

PolarIndex::PolarIndex(const OccupancyGrid& grid) : grid_(grid) {
  if (!polar_index_applies(grid))
    throw std::invalid_argument("the polar index needs regular azimuths and dB_H <= the row spacing");
}

void PolarIndex::locate_weights(const double* x, const double* y, const double*, const std::int32_t* bin,
                                const std::int32_t* regular_row, std::size_t n, float* weight) const {
  for (std::size_t k = 0; k < n; ++k) weight[k] = regular_cell_weight(grid_, bin[k], regular_row[k], x[k], y[k]);
}

}  // namespace liraco
