#include "liraco/index/posed_row_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "liraco/index/posed_frusta_index.hpp"
#include "liraco/occupancy/polar_point.hpp"

namespace liraco {
namespace {

// Range cell b holds the points with range_scale / rho in [b, b + 1): every cell spans the same
// step of 1 / rho, so a row shifted by s moves its wedge across at most s / range_scale of
// azimuth within one cell. The last cell takes everything within range_scale / (cells - 1).
constexpr double kRangeScaleM = 64.0;
constexpr int kRangeCells = 65;         // the last one: within 1 m
constexpr int kAzimuthCellsPerRow = 1;  // 2 was no faster (ORR, a simulated drive)
// Beyond the rounding of a point's cell in single precision (fast_atan2f within 1e-6 rad, its
// inputs' and the cell's product within 1e-6 rad together; 1 / rho within 1e-6 relative) and of
// the wedge edges and the asin below.
constexpr double kAzimuthMarginRad = 1e-5;
constexpr double kRangeMargin = 1e-6;  // relative
constexpr double kBandMargin = 1e-5;   // relative, on tan^2 of the band

// The azimuth in the reference frame of a point at reference range rho on the ray from `t` along
// direction (dx, dy) at angle `alpha`: alpha + asin((d x t) / rho), valid for rho > |t|.
double apparent_azimuth_rad(double alpha, double dx, double dy, double tx, double ty, double rho) {
  if (std::isinf(rho)) return alpha;
  return alpha + std::asin(std::clamp((dx * ty - dy * tx) / rho, -1.0, 1.0));
}

// The bin band_sample gives a row-frame range, unrounded.
double bin_position(const OccupancyGrid& grid, double range_m) {
  return (range_m - grid.range.offset_m) * grid.inverse_resolution - grid.range.bin_centre_fraction + 0.5;
}

std::vector<std::vector<int>> occupied_bins_by_row(const OccupancyGrid& grid) {
  std::vector<std::vector<int>> bins(static_cast<std::size_t>(grid.num_rows));
  for (const OccupiedCell& cell : grid.cells)
    if (grid.weight_at(cell.row, cell.bin) != 0.0f) bins[cell.row].push_back(cell.bin);
  for (std::vector<int>& row : bins) {
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
  }
  return bins;
}

// Whether a row has an occupied bin that a row-frame range within [low_m, high_m] can fall in
// (one bin of slack either side).
bool occupied_within(const OccupancyGrid& grid, const std::vector<int>& bins, double low_m, double high_m) {
  const double first = std::floor(bin_position(grid, low_m)) - 1.0;
  const double last = std::isinf(high_m) ? std::numeric_limits<double>::infinity()
                                         : std::floor(bin_position(grid, high_m)) + 1.0;
  const auto it =
      std::lower_bound(bins.begin(), bins.end(), first, [](int bin, double x) { return bin < x; });
  return it != bins.end() && *it <= last;
}

}  // namespace

PosedRowTable::PosedRowTable(const OccupancyGrid& grid, const std::vector<RowPose>& row_pose,
                             const std::vector<RowWedge>& wedge)
    : azimuth_cells_(std::max(1, kAzimuthCellsPerRow * grid.num_rows)),
      range_cells_(kRangeCells),
      cells_per_rad_(azimuth_cells_ / (2.0 * kPi)),
      range_scale_m_(kRangeScaleM),
      tan2_band_(grid.tan_half_vertical * grid.tan_half_vertical) {
  if (grid.num_rows > 65536) throw std::invalid_argument("posed frusta: at most 65536 rows");
  for (const RowPose& pose : row_pose)
    max_shift_m_ = std::max(max_shift_m_, std::hypot(pose.tx_m, pose.ty_m));
  const std::vector<std::vector<int>> bins = occupied_bins_by_row(grid);
  std::vector<std::pair<std::uint32_t, CellRow>> cell_row;                   // rows ascending
  std::vector<std::pair<std::uint32_t, std::uint32_t>> band_row_everywhere;  // (band, row)
  // Row `row` over azimuths [lower, upper] (table units, unwrapped) of range cell `range_cell`.
  const auto mark = [&](int range_cell, double lower, double upper, int row) {
    const long first = static_cast<long>(std::floor(lower)), last = static_cast<long>(std::floor(upper));
    if (last - first + 1 >= azimuth_cells_) {
      band_row_everywhere.emplace_back(static_cast<std::uint32_t>(range_cell),
                                       static_cast<std::uint32_t>(row));
      return;
    }
    for (long c = first; c <= last; ++c) {
      const long azimuth_cell = ((c % azimuth_cells_) + azimuth_cells_) % azimuth_cells_;
      const double unwrap = static_cast<double>(c - azimuth_cell);  // the interval as seen from this cell
      const CellRow entry{static_cast<float>(lower - unwrap), static_cast<float>(upper - unwrap),
                          static_cast<std::uint32_t>(row)};
      cell_row.emplace_back(static_cast<std::uint32_t>(range_cell * azimuth_cells_ + azimuth_cell), entry);
    }
  };
  for (int row = 0; row < grid.num_rows; ++row) {
    if (bins[row].empty()) continue;
    const RowPose& pose = row_pose[row];
    const double shift = std::hypot(pose.tx_m, pose.ty_m);
    // The widened wedge's edges turned into the reference frame.
    const RowWedge& w = wedge[row];
    const double lo_x = pose.cos_theta * w.lower_x - pose.sin_theta * w.lower_y;
    const double lo_y = pose.sin_theta * w.lower_x + pose.cos_theta * w.lower_y;
    const double hi_x = pose.cos_theta * w.upper_x - pose.sin_theta * w.upper_y;
    const double hi_y = pose.sin_theta * w.upper_x + pose.cos_theta * w.upper_y;
    const double alpha_lo = std::atan2(lo_y, lo_x);
    const double alpha_hi = alpha_lo + std::atan2(lo_x * hi_y - lo_y * hi_x, lo_x * hi_x + lo_y * hi_y);
    for (int b = 0; b < range_cells_; ++b) {
      const double rho0 = b == range_cells_ - 1 ? 0.0 : range_scale_m_ / (b + 1) * (1.0 - kRangeMargin);
      const double rho1 =
          b == 0 ? std::numeric_limits<double>::infinity() : range_scale_m_ / b * (1.0 + kRangeMargin);
      if (!occupied_within(grid, bins[row], std::max(0.0, rho0 - shift), rho1 + shift)) continue;
      if (!w.usable || rho0 <= shift * (1.0 + kRangeMargin) + 1e-6) {
        mark(b, 0.0, static_cast<double>(azimuth_cells_), row);
        continue;
      }
      const double low = std::min(apparent_azimuth_rad(alpha_lo, lo_x, lo_y, pose.tx_m, pose.ty_m, rho0),
                                  apparent_azimuth_rad(alpha_lo, lo_x, lo_y, pose.tx_m, pose.ty_m, rho1));
      const double high = std::max(apparent_azimuth_rad(alpha_hi, hi_x, hi_y, pose.tx_m, pose.ty_m, rho0),
                                   apparent_azimuth_rad(alpha_hi, hi_x, hi_y, pose.tx_m, pose.ty_m, rho1));
      mark(b, (low - kAzimuthMarginRad + kPi) * cells_per_rad_,
           (high + kAzimuthMarginRad + kPi) * cells_per_rad_, row);
    }
  }
  // Counting sort by cell, stable, so each cell's rows stay ascending.
  const std::size_t cells = static_cast<std::size_t>(range_cells_) * static_cast<std::size_t>(azimuth_cells_);
  begin_.assign(cells + 1, 0);
  for (const auto& [cell, row] : cell_row) ++begin_[cell + 1];
  std::partial_sum(begin_.begin(), begin_.end(), begin_.begin());
  rows_.resize(cell_row.size());
  std::vector<std::uint32_t> next(begin_.begin(), begin_.end() - 1);
  for (const auto& [cell, row] : cell_row) rows_[next[cell]++] = row;
  everywhere_begin_.assign(static_cast<std::size_t>(range_cells_) + 1, 0);
  for (const auto& [band, row] : band_row_everywhere) ++everywhere_begin_[band + 1];
  std::partial_sum(everywhere_begin_.begin(), everywhere_begin_.end(), everywhere_begin_.begin());
  everywhere_rows_.resize(band_row_everywhere.size());
  std::vector<std::uint32_t> next_band(everywhere_begin_.begin(), everywhere_begin_.end() - 1);
  for (const auto& [band, row] : band_row_everywhere) {
    everywhere_rows_[next_band[band]++] = row;
    first_everywhere_cell_ =
        std::min(first_everywhere_cell_, static_cast<std::int32_t>(band) * azimuth_cells_);
  }
}

// In single precision (twice the lanes): the table's margins cover its rounding.
__attribute__((target_clones("avx512f", "avx2", "default"))) void PosedRowTable::cells_of(
    const double* x, const double* y, const double* z, std::size_t n, std::int32_t* cell,
    float* azimuth) const {
  const float last_range_cell = static_cast<float>(range_cells_ - 1);
  const float last_azimuth_cell = static_cast<float>(azimuth_cells_ - 1);
  const float tan2 = static_cast<float>(tan2_band_ * (1.0 + kBandMargin)),
              shift = static_cast<float>(max_shift_m_);
  const float cells_per_rad = static_cast<float>(cells_per_rad_),
              range_scale = static_cast<float>(range_scale_m_);
  const float pi = static_cast<float>(kPi);
  const std::int32_t azimuth_cells = azimuth_cells_, empty = -1;
  for (std::size_t k = 0; k < n; ++k) {
    const float xf = static_cast<float>(x[k]), yf = static_cast<float>(y[k]), zf = static_cast<float>(z[k]);
    const float rho = std::sqrt(xf * xf + yf * yf);
    const float reach = rho * (1.0f + static_cast<float>(kRangeMargin)) + shift + 1e-3f;
    const bool in_reach = zf * zf <= reach * reach * tan2;
    const float position = (fast_atan2f(yf, xf) + pi) * cells_per_rad;
    const float azimuth_cell = std::min(std::max(position, 0.0f), last_azimuth_cell);
    const float range_cell = std::min(range_scale / rho, last_range_cell);
    const std::int32_t c =
        static_cast<std::int32_t>(range_cell) * azimuth_cells + static_cast<std::int32_t>(azimuth_cell);
    cell[k] = in_reach ? c : empty;
    azimuth[k] = position;
  }
}

}  // namespace liraco
