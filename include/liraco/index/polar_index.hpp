#pragma once
// Direct O(1) lookup in a regular polar sweep. The batch lookup reads the cells' weight codes
// packed four to a byte (a 400 x 1680 sweep in 168 KiB), so a sweep's codes stay in the core's
// L2 cache while its points stream past; byte codes (672 KiB) did not.
#include <cstdint>
#include <vector>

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

 private:
  float packed_weight(std::size_t cell) const {
    return grid_.weight_of_code[(packed_codes_[cell >> 2] >> (2 * (cell & 3))) & 3u];
  }

  const OccupancyGrid& grid_;
  std::vector<std::uint8_t> packed_codes_;  // cell c's code in bits 2 (c % 4) of byte c / 4
};

}  // namespace liraco
