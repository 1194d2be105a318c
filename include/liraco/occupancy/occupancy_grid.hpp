#pragma once
// The weighted occupancy frusta of one radar sweep, in the sweep's polar grid.
//
// Cell (row i, bin j) covers range [r_j - dr/2, r_j + dr/2) with r_j the bin's range, azimuth
// [c_i - dB_H/2, c_i + dB_H/2) with c_i the row's centre azimuth, and |z| <= h(r)/2 with
// h(r) = 2 r tan(dB_V/2) evaluated at the point's own range.
#include <array>
#include <cstdint>
#include <vector>

#include "liraco/data/radar_sweep.hpp"
#include "liraco/occupancy/cell_codes.hpp"
#include "liraco/occupancy/occupancy_options.hpp"

namespace liraco {

struct OccupiedCell {
  int row = 0;
  int bin = 0;
  float weight = 0.0f;
};

struct OccupancyGrid {
  int num_rows = 0;
  int num_bins = 0;  // bins kept: 0 .. num_bins-1 of the sweep
  int min_bin = 0;   // first bin inside [min_range, max_range]
  int max_bin = -1;  // last bin inside it
  RangeReading range;
  bool regular_azimuths = false;
  double azimuth_spacing_rad = 0.0;
  double inverse_azimuth_spacing = 0.0;  // 1 / azimuth_spacing_rad
  double inverse_resolution = 0.0;       // 1 / range.resolution_m
  double first_row_lower_rad = 0.0;  // c_0 - dB_H/2
  double half_horizontal_rad = 0.0;  // dB_H / 2
  double tan_half_vertical = 0.0;    // tan(dB_V / 2)
  std::vector<double> row_centre_rad;
  // num_rows x num_bins codes into weight_of_code (cell row * num_bins + bin), packed: the
  // lookups' cache misses are most of an evaluation's cost on a sweep's in-band points.
  CellCodes weight_code;
  std::array<float, 3> weight_of_code{0.0f, 1.0f, 1.5f};
  std::vector<OccupiedCell> cells;

  float weight_at(int row, int bin) const { return weight_of_cell(cell_of(row, bin)); }
  float weight_of_cell(std::size_t cell) const { return weight_of_code[weight_code[cell]]; }
  std::size_t cell_of(int row, int bin) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(num_bins) + static_cast<std::size_t>(bin);
  }
  double bin_lower_m(int bin) const { return range.range_of_bin_m(bin) - 0.5 * range.resolution_m; }
  double bin_upper_m(int bin) const { return range.range_of_bin_m(bin) + 0.5 * range.resolution_m; }
  double min_range_edge_m() const { return bin_lower_m(min_bin); }
  double max_range_edge_m() const { return bin_upper_m(max_bin); }
};

// Builds the grid; throws InputError (naming the sweep) when nothing is left after cropping.
OccupancyGrid build_occupancy_grid(const RadarSweep& sweep, const OccupancyOptions& options,
                                   double dataset_min_range_m);

}  // namespace liraco
