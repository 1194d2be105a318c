#include "liraco/occupancy/occupancy_grid.hpp"

#include <cmath>

#include "liraco/geometry/rotation.hpp"
#include "liraco/util/input_error.hpp"

namespace liraco {
namespace {

void set_bin_limits(OccupancyGrid& grid, double min_range_m, double max_range_m, int sweep_bins) {
  grid.min_bin = sweep_bins;
  grid.max_bin = -1;
  for (int bin = 0; bin < sweep_bins; ++bin) {
    const double centre = grid.range.range_of_bin_m(bin);
    if (centre < min_range_m || centre > max_range_m || grid.bin_lower_m(bin) <= 0.0) continue;
    grid.min_bin = std::min(grid.min_bin, bin);
    grid.max_bin = std::max(grid.max_bin, bin);
  }
  grid.num_bins = grid.max_bin + 1;
}

}  // namespace

OccupancyGrid build_occupancy_grid(const RadarSweep& sweep, const OccupancyOptions& options,
                                   double dataset_min_range_m) {
  OccupancyGrid grid;
  grid.num_rows = sweep.num_rows;
  grid.range = sweep.range;
  grid.regular_azimuths = sweep.has_regular_azimuths();
  grid.azimuth_spacing_rad = sweep.azimuth_spacing_rad();
  grid.inverse_azimuth_spacing = 1.0 / grid.azimuth_spacing_rad;
  grid.inverse_resolution = 1.0 / grid.range.resolution_m;
  grid.half_horizontal_rad = 0.5 * deg_to_rad(options.horizontal_beamwidth_deg);
  grid.tan_half_vertical = std::tan(0.5 * deg_to_rad(options.vertical_beamwidth_deg));
  grid.row_centre_rad.resize(sweep.num_rows);
  for (int row = 0; row < sweep.num_rows; ++row) grid.row_centre_rad[row] = sweep.row_centre_azimuth_rad(row);
  grid.first_row_lower_rad = grid.row_centre_rad.empty() ? 0.0 : grid.row_centre_rad[0] - grid.half_horizontal_rad;
  set_bin_limits(grid, options.min_range_m.value_or(dataset_min_range_m), options.max_range_m, sweep.num_bins);
  if (grid.max_bin < grid.min_bin)
    throw InputError(sweep.source_path, "no radar bins left inside the range limits");
  grid.weight_code.assign_empty(static_cast<std::size_t>(grid.num_rows) * grid.num_bins);
  grid.weight_of_code = {0.0f, static_cast<float>(options.weak_weight), static_cast<float>(options.strong_weight)};
  for (int row = 0; row < grid.num_rows; ++row) {
    if (!sweep.row_valid[row]) continue;
    for (int bin = grid.min_bin; bin <= grid.max_bin; ++bin) {
      const std::uint8_t code = options.weight_code_of(sweep.power_at(row, bin));
      if (code == 0) continue;
      grid.weight_code.set(grid.cell_of(row, bin), code);
      grid.cells.push_back({row, bin, grid.weight_of_code[code]});
    }
  }
  return grid;
}

}  // namespace liraco
