#include "liraco/index/polar_index.hpp"

#include <stdexcept>

namespace liraco {

PolarIndex::PolarIndex(const OccupancyGrid& grid) : grid_(grid) {
  if (!polar_index_applies(grid))
    throw std::invalid_argument("the polar index needs regular azimuths and dB_H <= the row spacing");
}

void PolarIndex::locate_weights(const double* x, const double* y, const double*, const std::int32_t* bin,
                                const std::int32_t* regular_row, std::size_t n, float* weight) const {
  // Branch-free but for the rare near-edge row, so the weight loads of a batch overlap.
  for (std::size_t k = 0; k < n; ++k) {
    int row = regular_row[k];
    if (row == BandSample::kRowUnknown && bin[k] >= 0) row = regular_row_of(grid_, x[k], y[k]);
    const bool found = (bin[k] >= 0) & (row >= 0);
    weight[k] = found ? grid_.weight_of_cell(grid_.cell_of(row, bin[k])) : 0.0f;
  }
}

}  // namespace liraco
