#include "liraco/cost/occupancy_pyramid.hpp"

#include <algorithm>
#include <stdexcept>

#include "liraco/index/polar_index.hpp"

namespace liraco {

OccupancyGrid coarsen_grid(const OccupancyGrid& grid, int factor) {
  if (factor < 1 || grid.num_rows % factor != 0)
    throw std::invalid_argument("the pyramid factor must divide the number of radar rows");
  if (factor == 1) return grid;
  OccupancyGrid coarse = grid;
  coarse.num_rows = grid.num_rows / factor;
  coarse.min_bin = grid.min_bin / factor;
  coarse.max_bin = grid.max_bin / factor;
  coarse.num_bins = coarse.max_bin + 1;
  coarse.range.resolution_m = grid.range.resolution_m * factor;
  coarse.range.bin_centre_fraction = (0.5 * (factor - 1) + grid.range.bin_centre_fraction) / factor;
  coarse.inverse_resolution = 1.0 / coarse.range.resolution_m;
  coarse.azimuth_spacing_rad = grid.azimuth_spacing_rad * factor;
  coarse.inverse_azimuth_spacing = 1.0 / coarse.azimuth_spacing_rad;
  coarse.half_horizontal_rad = grid.half_horizontal_rad * factor;
  coarse.first_row_lower_rad = grid.first_row_lower_rad;
  coarse.row_centre_rad.resize(coarse.num_rows);
  for (int row = 0; row < coarse.num_rows; ++row)
    coarse.row_centre_rad[row] = grid.first_row_lower_rad + (row + 0.5) * coarse.azimuth_spacing_rad;
  coarse.weight_code.assign_empty(static_cast<std::size_t>(coarse.num_rows) * coarse.num_bins);
  for (int row = 0; row < grid.num_rows; ++row)
    for (int bin = grid.min_bin; bin <= grid.max_bin; ++bin) {
      const std::size_t merged = coarse.cell_of(row / factor, bin / factor);
      coarse.weight_code.set(merged, std::max(coarse.weight_code[merged], grid.weight_code[grid.cell_of(row, bin)]));
    }
  coarse.cells.clear();
  for (int row = 0; row < coarse.num_rows; ++row)
    for (int bin = coarse.min_bin; bin <= coarse.max_bin; ++bin)
      if (const std::uint8_t code = coarse.weight_code[coarse.cell_of(row, bin)])
        coarse.cells.push_back({row, bin, coarse.weight_of_code[code]});
  return coarse;
}

std::vector<PreparedFrame> coarsen_frames(const std::vector<PreparedFrame>& frames, int factor, int point_stride) {
  std::vector<PreparedFrame> out;
  for (const PreparedFrame& frame : frames) {
    PreparedFrame coarse;
    auto grid = std::make_shared<OccupancyGrid>(coarsen_grid(*frame.grid, factor));
    coarse.motion = frame.motion;
    coarse.reference_time_us = frame.reference_time_us;
    coarse.deskew_twist = frame.deskew_twist;
    coarse.deskew_times = {frame.deskew_times.first_s, frame.deskew_times.step_s, {}};  // ticks: below
    if (frame.posed) {  // a merged row takes the pose of its middle fine row
      std::vector<RowPose> poses(static_cast<std::size_t>(grid->num_rows));
      for (int row = 0; row < grid->num_rows; ++row) poses[row] = frame.posed->row_poses()[row * factor + factor / 2];
      coarse.posed = std::make_shared<PosedFrustaIndex>(*grid, std::move(poses));
      coarse.index = coarse.posed;
    } else {
      coarse.index = make_containment_index(*grid, IndexKind::kAuto);
    }
    coarse.grid = std::move(grid);
    for (std::size_t i = 0; i < frame.size(); i += static_cast<std::size_t>(std::max(1, point_stride))) {
      coarse.x_m.push_back(frame.x_m[i]);
      coarse.y_m.push_back(frame.y_m[i]);
      coarse.z_m.push_back(frame.z_m[i]);
      if (frame.posed) coarse.deskew_times.ticks.push_back(frame.deskew_times.ticks[i]);
    }
    out.push_back(std::move(coarse));
  }
  return out;
}

}  // namespace liraco
