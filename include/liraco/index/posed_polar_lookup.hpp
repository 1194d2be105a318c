#pragma once
// An approximation of the posed frusta, kept only to measure against the exact Embree index
// (liraco bench, docs/performance.md): take the point's row in the reference frame's polar
// grid, move the point into that row's frame, and repeat while the row changes (each row is
// turned by at most a fraction of the row spacing per row, so this settles in one or two
// steps). It misses a point held by two posed frusta (the seam where the sweep's first and
// last rows overlap, rows pushed apart by the motion) and anything the first guess cannot
// reach; the Embree index does not.
#include <vector>

#include "liraco/index/posed_frusta_index.hpp"

namespace liraco {

class PosedPolarLookup {
 public:
  // The grid must be regular; `grid` must outlive the lookup.
  PosedPolarLookup(const OccupancyGrid& grid, std::vector<RowPose> row_pose, Restrainer restrainer);
  PosedContainment locate(double x, double y, double z) const;

 private:
  const OccupancyGrid& grid_;
  std::vector<RowPose> row_pose_;
  Restrainer restrainer_;
};

}  // namespace liraco
