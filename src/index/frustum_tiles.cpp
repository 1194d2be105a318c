#include "liraco/index/frustum_tiles.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "liraco/geometry/rotation.hpp"
#include "liraco/index/frustum_runs.hpp"

namespace liraco {
namespace {

// The tiling before shrinking: range intervals of `bins_per_interval` bins from min_bin, and
// interval i's rows cut every rows_per_tile[i] rows.
struct TileLayout {
  int first_bin = 0;  // the grid's min_bin
  int bins_per_interval = 1;
  std::vector<int> rows_per_tile;
  std::vector<std::size_t> first_slot;  // interval i's tiles are slots first_slot[i] ...

  std::size_t slot(int row, int bin) const {
    const auto interval = static_cast<std::size_t>((bin - first_bin) / bins_per_interval);
    return first_slot[interval] + static_cast<std::size_t>(row / rows_per_tile[interval]);
  }
};

TileLayout tile_layout(const OccupancyGrid& grid, double side_m, int max_rows) {
  TileLayout layout;
  layout.first_bin = grid.min_bin;
  layout.bins_per_interval = std::max(1, static_cast<int>(std::lround(side_m / grid.range.resolution_m)));
  const double mean_spacing_rad = 2.0 * kPi / grid.num_rows;
  std::size_t slots = 0;
  for (int first = grid.min_bin; first <= grid.max_bin; first += layout.bins_per_interval) {
    const int last = std::min(grid.max_bin, first + layout.bins_per_interval - 1);
    const double mid_range_m = 0.5 * (std::max(0.0, grid.bin_lower_m(first)) + grid.bin_upper_m(last));
    const double across_m = std::max(mid_range_m * mean_spacing_rad, 1e-9);  // one row at mid range
    const int rows = std::clamp(static_cast<int>(std::lround(side_m / across_m)), 1, max_rows);
    layout.rows_per_tile.push_back(rows);
    layout.first_slot.push_back(slots);
    slots += static_cast<std::size_t>((grid.num_rows + rows - 1) / rows);
  }
  layout.first_slot.push_back(slots);
  return layout;
}

void include_bounds(RTCBounds& into, const RTCBounds& bounds) {
  into.lower_x = std::min(into.lower_x, bounds.lower_x);
  into.lower_y = std::min(into.lower_y, bounds.lower_y);
  into.lower_z = std::min(into.lower_z, bounds.lower_z);
  into.upper_x = std::max(into.upper_x, bounds.upper_x);
  into.upper_y = std::max(into.upper_y, bounds.upper_y);
  into.upper_z = std::max(into.upper_z, bounds.upper_z);
}

}  // namespace

std::vector<FrustumTile> make_frustum_tiles(const OccupancyGrid& grid, double side_m, int max_rows) {
  const TileLayout layout = tile_layout(grid, side_m, max_rows);
  constexpr int kNone = -1;
  std::vector<FrustumTile> slots(layout.first_slot.back(), FrustumTile{kNone, kNone, kNone, kNone});
  for (const OccupiedCell& cell : grid.cells) {
    if (cell.bin < grid.min_bin || cell.bin > grid.max_bin || grid.weight_at(cell.row, cell.bin) == 0.0f)
      continue;
    FrustumTile& tile = slots[layout.slot(cell.row, cell.bin)];
    if (tile.row_begin == kNone) {
      tile = {cell.row, cell.row + 1, cell.bin, cell.bin + 1};
      continue;
    }
    tile.row_begin = std::min(tile.row_begin, cell.row);
    tile.row_end = std::max(tile.row_end, cell.row + 1);
    tile.bin_begin = std::min(tile.bin_begin, cell.bin);
    tile.bin_end = std::max(tile.bin_end, cell.bin + 1);
  }
  std::vector<FrustumTile> tiles;
  for (const FrustumTile& tile : slots)
    if (tile.row_begin != kNone) tiles.push_back(tile);
  return tiles;
}

RTCBounds frustum_tile_bounds(const OccupancyGrid& grid, const FrustumTile& tile) {
  RTCBounds bounds = frustum_run_bounds(grid, {tile.row_begin, tile.bin_begin, tile.bin_end});
  for (int row = tile.row_begin + 1; row < tile.row_end; ++row)
    include_bounds(bounds, frustum_run_bounds(grid, {row, tile.bin_begin, tile.bin_end}));
  return bounds;
}

}  // namespace liraco
