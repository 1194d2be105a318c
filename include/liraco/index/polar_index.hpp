#pragma once
// Direct O(1) lookup in a regular polar sweep.
#include "liraco/index/containment_index.hpp"

namespace liraco {

// The weight of the cell holding a point of a regular sweep, from its band sample's bin (-1:
// outside the band) and the batch's row guess (BandSample::regular_row; kRowUnknown near an edge,
// decided exactly here). Branch-free but for that rare row, so a batch's weight loads overlap.
__attribute__((always_inline)) inline float regular_cell_weight(const OccupancyGrid& grid, std::int32_t bin,
                                                                std::int32_t row_guess, double x, double y) {
  int row = row_guess;
  if (row == BandSample::kRowUnknown && bin >= 0) [[unlikely]]
    row = regular_row_of(grid, x, y);
  const bool found = (bin >= 0) & (row >= 0);
  return found ? grid.weight_of_cell(grid.cell_of(found ? row : 0, found ? bin : 0)) : 0.0f;
}

class PolarIndex final : public ContainmentIndex {
 public:
  explicit PolarIndex(const OccupancyGrid& grid);  // throws std::invalid_argument if !applies
  Containment locate(double x, double y, double z, const BandSample& sample) const override {
    (void)z;
    const int row = regular_row_of(grid_, x, y);
    if (row < 0) return {};
    const float weight = grid_.weight_at(row, sample.bin);
    if (weight == 0.0f) return {};
    return {weight, row, sample.bin};
  }
  void locate_weights(const double* x, const double* y, const double* z, const std::int32_t* bin,
                      const std::int32_t* regular_row, std::size_t n, float* weight) const override;
  const char* name() const override { return "polar"; }
  bool reads_grid_directly() const override { return true; }

 private:
  const OccupancyGrid& grid_;
};

}  // namespace liraco
