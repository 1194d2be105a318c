#include "liraco/occupancy/weight_pyramid.hpp"

#include <algorithm>
#include <stdexcept>

namespace liraco {
namespace {

int levels_for(int n) {
  int levels = 1;
  while ((1 << (levels - 1)) < n) ++levels;
  return levels;
}

// The level whose blocks are at least n long: ceil(log2 n).
int level_of_span(int n) {
  int level = 0;
  while ((1 << level) < n) ++level;
  return level;
}

}  // namespace

WeightPyramid::WeightPyramid(const OccupancyGrid& grid) {
  if (grid.num_rows <= 0 || grid.num_bins <= 0) throw std::invalid_argument("an empty grid has no weight pyramid");
  // Keys rank the three codes by weight, so the largest key is the largest weight.
  int key_of_code[3] = {0, 1, 2};
  if (grid.weight_of_code[1] > grid.weight_of_code[2]) key_of_code[1] = 2, key_of_code[2] = 1;
  for (int code = 0; code < 3; ++code) weight_of_key_[key_of_code[code]] = grid.weight_of_code[code];
  row_levels_ = levels_for(grid.num_rows);
  bin_levels_ = levels_for(grid.num_bins);
  levels_.resize(static_cast<std::size_t>(row_levels_) * bin_levels_);
  Level& base = levels_[0];
  base.rows = grid.num_rows;
  base.bins = grid.num_bins;
  base.key.assign(static_cast<std::size_t>(base.rows) * base.bins, 0);
  for (const OccupiedCell& cell : grid.cells)
    base.key[grid.cell_of(cell.row, cell.bin)] =
        static_cast<std::uint8_t>(key_of_code[grid.weight_code[grid.cell_of(cell.row, cell.bin)]]);
  for (int i = 0; i < row_levels_; ++i) {
    for (int j = 0; j < bin_levels_; ++j) {
      if (i == 0 && j == 0) continue;
      // From the level one step finer along bins (j > 0) or rows.
      const Level& finer = j > 0 ? level(i, j - 1) : level(i - 1, j);
      Level& out = levels_[static_cast<std::size_t>(i) * bin_levels_ + j];
      out.rows = j > 0 ? finer.rows : (finer.rows + 1) / 2;
      out.bins = j > 0 ? (finer.bins + 1) / 2 : finer.bins;
      out.key.assign(static_cast<std::size_t>(out.rows) * out.bins, 0);
      for (int r = 0; r < out.rows; ++r)
        for (int b = 0; b < out.bins; ++b) {
          const int r0 = j > 0 ? r : 2 * r, b0 = j > 0 ? 2 * b : b;
          const int r1 = j > 0 ? r0 : std::min(r0 + 1, finer.rows - 1);
          const int b1 = j > 0 ? std::min(b0 + 1, finer.bins - 1) : b0;
          const std::size_t w = static_cast<std::size_t>(finer.bins);
          out.key[static_cast<std::size_t>(r) * out.bins + b] =
              std::max({finer.key[r0 * w + b0], finer.key[r0 * w + b1], finer.key[r1 * w + b0], finer.key[r1 * w + b1]});
        }
    }
  }
}

float WeightPyramid::max_weight(int row_first, int row_last, int bin_first, int bin_last) const {
  const int i = level_of_span(row_last - row_first + 1), j = level_of_span(bin_last - bin_first + 1);
  const Level& at = level(std::min(i, row_levels_ - 1), std::min(j, bin_levels_ - 1));
  const int shift_rows = std::min(i, row_levels_ - 1), shift_bins = std::min(j, bin_levels_ - 1);
  const int r0 = row_first >> shift_rows, r1 = row_last >> shift_rows;
  const int b0 = bin_first >> shift_bins, b1 = bin_last >> shift_bins;
  const std::size_t w = static_cast<std::size_t>(at.bins);
  const std::uint8_t key = std::max({at.key[r0 * w + b0], at.key[r0 * w + b1], at.key[r1 * w + b0], at.key[r1 * w + b1]});
  return weight_of_key_[key];
}

std::size_t WeightPyramid::bytes() const {
  std::size_t n = 0;
  for (const Level& l : levels_) n += l.key.size();
  return n;
}

}  // namespace liraco
