#include "liraco/index/posed_polar_lookup.hpp"

#include <stdexcept>

#include "liraco/index/containment_index.hpp"
#include "liraco/occupancy/polar_point.hpp"

namespace liraco {

PosedPolarLookup::PosedPolarLookup(const OccupancyGrid& grid, std::vector<RowPose> row_pose, Restrainer restrainer)
    : grid_(grid), row_pose_(std::move(row_pose)), restrainer_(restrainer) {
  if (!polar_index_applies(grid)) throw std::invalid_argument("the posed polar lookup needs a regular grid");
  if (static_cast<int>(row_pose_.size()) != grid.num_rows) throw std::invalid_argument("one pose per row is needed");
}

PosedContainment PosedPolarLookup::locate(double x, double y, double z) const {
  int row = regular_row_of(grid_, x, y);
  if (row < 0) return {};
  double qx = x, qy = y;
  for (int step = 0; step < 3; ++step) {
    const RowPose::Planar q = row_pose_[row].into_row(x, y);
    qx = q.x;
    qy = q.y;
    const int next = regular_row_of(grid_, qx, qy);
    if (next == row || next < 0) break;
    row = next;
  }
  if (regular_row_of(grid_, qx, qy) != row) return {};
  const BandSample sample = band_sample(grid_, qx, qy, z);
  if (!sample.in_band) return {};
  const float weight = grid_.weight_at(row, sample.bin);
  if (weight == 0.0f) return {};
  return {restrainer_value(restrainer_, z, sample.half_height_m) * weight, weight, row, sample.bin};
}

}  // namespace liraco
