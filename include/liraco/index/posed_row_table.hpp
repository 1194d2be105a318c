#pragma once
// Which rows' posed frusta can hold a reference-frame point, looked up from the point's azimuth
// and inverse horizontal range in the reference frame: the motion-compensated index's candidate
// search. A row posed by a shift t and a turn sees a point at reference range rho and azimuth a
// at its own azimuth a - turn - asin((d x t) / rho) (d the direction it looks in), so every row's
// wedge covers a computable interval of reference azimuths in each band of 1 / rho; a cell of the
// table lists the rows whose wedge reaches it and that have an occupied bin within the band's
// reach, widened by the row's shift. A superset: the exact test in the row's frame decides.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "liraco/occupancy/occupancy_grid.hpp"

namespace liraco {

struct RowPose;
struct RowWedge;

class PosedRowTable {
 public:
  // `wedge[i]` is row i's conservative azimuth interval in its own frame (row_wedges). Throws
  // std::invalid_argument past 65536 rows.
  PosedRowTable(const OccupancyGrid& grid, const std::vector<RowPose>& row_pose,
                const std::vector<RowWedge>& wedge);

  // cell[k]: the table cell of reference-frame point k, or -1 when no row can hold it (its height
  // is outside the band at any range within the largest shift); azimuth[k]: its azimuth in the
  // table's units, for CellRow::may_hold. Vectorised.
  void cells_of(const double* x, const double* y, const double* z, std::size_t n, std::int32_t* cell,
                float* azimuth) const;
  double max_shift_m() const { return max_shift_m_; }  // the farthest any row is moved

  // A row a cell lists, with the reference azimuths its wedge covers in the cell's band of
  // ranges (margins included): a point of the cell outside them is outside the row.
  struct CellRow {
    float lower, upper;  // the table's azimuth units
    std::uint32_t row;
    bool may_hold(float azimuth) const { return (azimuth >= lower) & (azimuth <= upper); }
  };
  std::span<const CellRow> rows_of(std::int32_t cell) const {
    return {rows_.data() + begin_[cell], rows_.data() + begin_[cell + 1]};
  }
  // The rows that reach every azimuth of the cell's band of ranges (near the radar, within a
  // row's shift of it, where a sweep with occupied bins there lists most of its rows): held once
  // per band instead of once per cell. Any cells_of answer (-1: none).
  std::span<const std::uint32_t> rows_everywhere(std::int32_t cell) const {
    if (cell < first_everywhere_cell_) return {};
    const auto band = static_cast<std::size_t>(cell / azimuth_cells_);
    return {everywhere_rows_.data() + everywhere_begin_[band],
            everywhere_rows_.data() + everywhere_begin_[band + 1]};
  }

 private:
  int azimuth_cells_ = 1;
  int range_cells_ = 1;
  double cells_per_rad_ = 0.0;
  double range_scale_m_ = 1.0;  // a point at range rho lies in range cell min(range_scale_m / rho, last)
  double max_shift_m_ = 0.0;
  double tan2_band_ = 0.0;
  std::vector<std::uint32_t> begin_;  // CSR: cell c's rows are rows_[begin_[c] .. begin_[c + 1])
  std::vector<CellRow> rows_;
  std::int32_t first_everywhere_cell_ = INT32_MAX;  // the first cell of the first band with such rows
  std::vector<std::uint32_t> everywhere_begin_;     // CSR by band of ranges
  std::vector<std::uint32_t> everywhere_rows_;
};

}  // namespace liraco
