#pragma once
// The coverage objective's per-cell sums of one frame (cell_coverage.hpp) fed by the kernel's
// accumulations. Private to src/cost.
#include "liraco/cost/cell_coverage.hpp"
#include "liraco/cost/cost_function.hpp"
#include "liraco/index/polar_index.hpp"
#include "near_band_batch.hpp"

namespace liraco::kernel {

// The coverage objective's cells of one frame: cell (row, bin) is row * bins + bin. In-band
// points no occupied frustum holds, where the frame cannot name their cell exactly (posed
// frusta, irregular rows), go to a bucket of the same shape after those, numbered by their
// nominal row in the reference frame; buckets are never occupied.
class CoverageSink {
 public:
  CoverageSink(const PreparedFrame& frame, CellCoverage& coverage)
      : frame_(frame),
        grid_(*frame.grid),
        bins_(static_cast<std::size_t>(grid_.num_bins)),
        cells_(static_cast<std::size_t>(grid_.num_rows) * bins_),
        rows_exact_(!frame.posed && polar_index_applies(grid_)),
        coverage_(coverage) {
    coverage_.reset(2 * cells_);
  }
  // A contained point of frusta as recorded: its cell is its row's on a regular sweep, else the
  // index's answer.
  void contained(const NearBandBatch& batch, std::size_t k, double h) {
    if (rows_exact_) {
      coverage_.add(cell(nominal_row(batch, k), batch.bin[k]), h);
      return;
    }
    BandSample sample;
    sample.in_band = true;
    sample.bin = batch.bin[k];
    const Containment found = frame_.index->locate(batch.x[k], batch.y[k], batch.z[k], sample);
    coverage_.add(cell(found.row, found.bin), h);
  }
  void contained_in(int row, int bin, double h) { coverage_.add(cell(row, bin), h); }
  void empty(const NearBandBatch& batch, std::size_t k, double h) {
    const int row = nominal_row(batch, k);
    if (row < 0) return;  // between rows
    coverage_.add(rows_exact_ ? cell(row, batch.bin[k]) : cells_ + cell(row, batch.bin[k]), h);
  }
  CoverageSums take(double saturation_weight) {
    return coverage_.take(saturation_weight, [&](std::uint32_t id) -> double {
      if (id >= cells_) return 0.0;
      return grid_.weight_at(static_cast<int>(id / bins_), static_cast<int>(id % bins_));
    });
  }

 private:
  std::size_t cell(int row, int bin) const {
    return static_cast<std::size_t>(row) * bins_ + static_cast<std::size_t>(bin);
  }
  int nominal_row(const NearBandBatch& batch, std::size_t k) const {
    return batch.row[k] == BandSample::kRowUnknown ? regular_row_of(grid_, batch.x[k], batch.y[k])
                                                   : batch.row[k];
  }

  const PreparedFrame& frame_;
  const OccupancyGrid& grid_;
  std::size_t bins_, cells_;
  bool rows_exact_;
  CellCoverage& coverage_;
};
// One whole frame on one thread (a cell's sum must be complete before it saturates).
CostValue accumulate_coverage(const PreparedFrame& frame, const DirectionGroups& groups, const Eigen::Matrix3d& R,
                              const Eigen::Vector3d& t, const CostOptions& options, CellCoverage& coverage);

}  // namespace liraco::kernel
