#include "liraco/index/polar_index.hpp"

#include <stdexcept>

namespace liraco {

PolarIndex::PolarIndex(const OccupancyGrid& grid) : grid_(grid) {
  if (!polar_index_applies(grid))
    throw std::invalid_argument("the polar index needs regular azimuths and dB_H <= the row spacing");
}

void PolarIndex::locate_weights(const double* x, const double* y, const double*, const std::int32_t* bin,
                                const std::int32_t* regular_row, std::size_t n, float* weight) const {
  for (std::size_t k = 0; k < n; ++k) {
    weight[k] = 0.0f;
    if (bin[k] < 0) continue;
    const int row = regular_row[k] == BandSample::kRowUnknown ? regular_row_of(grid_, x[k], y[k]) : regular_row[k];
    if (row >= 0) weight[k] = grid_.weight_at(row, bin[k]);
  }
}

}  // namespace liraco
