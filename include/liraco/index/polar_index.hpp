#pragma once
// Direct O(1) lookup in a regular polar sweep.
#include "liraco/index/containment_index.hpp"

namespace liraco {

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
