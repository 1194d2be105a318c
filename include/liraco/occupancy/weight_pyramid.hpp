#pragma once
// The largest cell weight of a grid over any rectangle of rows x bins in O(1): max-pooled copies
// of the weights in blocks of 2^i rows x 2^j bins for every (i, j). A rectangle of n rows lies in
// at most two blocks of 2^ceil(log2 n) rows (likewise bins), so four lookups answer it -- an upper
// bound, exact when the rectangle is aligned to its blocks. Memory: about 4 bytes per cell.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "liraco/occupancy/occupancy_grid.hpp"

namespace liraco {

class WeightPyramid {
 public:
  explicit WeightPyramid(const OccupancyGrid& grid);
  // At least the largest weight of the cells rows [row_first, row_last] x bins [bin_first,
  // bin_last] (inclusive, 0 <= first <= last < num_rows / num_bins; no wrap).
  float max_weight(int row_first, int row_last, int bin_first, int bin_last) const;
  std::size_t bytes() const;

 private:
  struct Level {
    int rows = 0, bins = 0;
    std::vector<std::uint8_t> key;  // row-major
  };
  const Level& level(int i, int j) const { return levels_[static_cast<std::size_t>(i) * bin_levels_ + j]; }
  int row_levels_ = 0, bin_levels_ = 0;
  std::vector<Level> levels_;     // (i, j) at i * bin_levels_ + j
  float weight_of_key_[3] = {0.0f, 0.0f, 0.0f};  // keys ordered by weight
};

}  // namespace liraco
