#pragma once
// Motion-compensated occupancy: every occupied frustum posed by its own row's time and
// expressed in the radar frame at one reference time (a LiDAR scan's). The frusta of a moving
// sweep no longer form a polar grid, so this index looks the rows that can hold a point up in a
// table of reference-frame azimuth and inverse range (posed_row_table.hpp), moves the point into
// each such row's own frame and tests it exactly there (band, range bin, azimuth interval), and
// scores it with the restrainer asked for, in that frame. Built once per (sweep, scan) pair.
// As a ContainmentIndex (the batch interface of the other indexes) it names the containing
// frustum with the largest I; with every row at the identity it is the sweep's polar grid.
#include <vector>

#include "liraco/occupancy/restrainer.hpp"
#include "liraco/index/containment_index.hpp"
#include "liraco/index/posed_row_table.hpp"
#include "liraco/occupancy/occupancy_grid.hpp"

namespace liraco {

// A planar pose: p_reference = R(theta) p_row + t.
struct RowPose {
  double cos_theta = 1.0, sin_theta = 0.0;
  double tx_m = 0.0, ty_m = 0.0;
  struct Planar {
    double x, y;
  };
  // A reference-frame point in the row's own frame: R(theta)^T (p - t). Exact for the identity.
  Planar into_row(double x, double y) const {
    const double dx = x - tx_m, dy = y - ty_m;
    return {cos_theta * dx + sin_theta * dy, -sin_theta * dx + cos_theta * dy};
  }
};

// Conservative azimuth tests that need no atan2: the row's interval widened by 1e-6 rad on each
// side (far beyond fast_atan2's error and the rounding of the cross products) as a wedge of two
// half-planes -- a point outside it is outside the row -- and narrowed by as much -- a point
// inside that is inside the row. The rest goes to the exact test.
struct RowWedge {
  double lower_x = 1.0, lower_y = 0.0;  // unit direction of the widened interval's lower edge
  double upper_x = 1.0, upper_y = 0.0;  // and of its upper edge
  bool usable = false;                  // the widened interval is narrower than pi

  // The interval narrowed by 1e-6 rad on each side: a point inside it lies in the row.
  double inner_lower_x = 1.0, inner_lower_y = 0.0, inner_upper_x = 1.0, inner_upper_y = 0.0;

  bool may_hold(double x, double y) const {
    return (!usable) |
           ((lower_x * y - lower_y * x >= 0.0) & (x * upper_y - y * upper_x >= 0.0));  // branch-free
  }
  bool surely_holds(double x, double y) const {
    return usable & (inner_lower_x * y - inner_lower_y * x > 0.0) &
           (x * inner_upper_y - y * inner_upper_x > 0.0);
  }
};

// One per row of the grid (every wedge `usable` = false when dB_H is that wide).
std::vector<RowWedge> row_wedges(const OccupancyGrid& grid);

struct PosedContainment {
  double value = 0.0;  // H * I of the best containing frustum (0: none)
  float weight = 0.0f;
  int row = -1;
  int bin = -1;
};

class PosedFrustaIndex final : public ContainmentIndex {
 public:
  // `row_pose[i]` poses row i in the reference frame; `grid` must outlive the index.
  PosedFrustaIndex(const OccupancyGrid& grid, std::vector<RowPose> row_pose);
  PosedFrustaIndex(const PosedFrustaIndex&) = delete;
  PosedFrustaIndex& operator=(const PosedFrustaIndex&) = delete;

  // The containing frustum with the largest H * I, H the restrainer in the frustum's own frame (a
  // point near the sweep's seam can lie in the first and the last rows at once); ties go to the
  // lower row.
  PosedContainment locate(double x, double y, double z, Restrainer restrainer) const;
  // out[k] = locate(x[k], y[k], z[k], restrainer) for a batch.
  void locate_all(const double* x, const double* y, const double* z, std::size_t n, Restrainer restrainer,
                  PosedContainment* out) const;
  // value[k] = locate_all's out[k].value, for callers that need only phi's terms.
  void locate_values(const double* x, const double* y, const double* z, std::size_t n, Restrainer restrainer,
                     double* value) const;

  // ContainmentIndex: the containing frustum with the largest I (H = 1, kContainmentRestrainer).
  // The reference frame's band sample is not used: in band in a row's own frame is what counts.
  Containment locate(double x, double y, double z, const BandSample& sample) const override;
  void locate_weights(const double* x, const double* y, const double* z, const std::int32_t* bin,
                      const std::int32_t* regular_row, std::size_t n, float* weight) const override;
  const char* name() const override { return "posed"; }
  static constexpr Restrainer kContainmentRestrainer = Restrainer::kBox;

  // The farthest any row is moved [m]: a point in band in some row's frame is within this of
  // being in band in the reference frame.
  double max_shift_m() const { return table_.max_shift_m(); }
  const std::vector<RowPose>& row_poses() const { return row_pose_; }

 private:
  // keep(k, candidate) for every frustum that holds point k.
  template <typename Keep>
  void locate_each(const double* x, const double* y, const double* z, std::size_t n, Restrainer restrainer,
                   const Keep& keep) const;

  const OccupancyGrid& grid_;
  std::vector<RowPose> row_pose_;
  bool exclusive_rows_;
  std::vector<RowWedge> row_wedge_;  // each row's cheap conservative azimuth test
  PosedRowTable table_;  // built from the members above
  std::vector<double> pose_cos_, pose_sin_, pose_tx_, pose_ty_;  // row_pose_ by field, for the batch's gathers
};

// The brute-force reference: every occupied cell tested in its row's frame.
PosedContainment locate_posed_brute_force(const OccupancyGrid& grid, const std::vector<RowPose>& row_pose,
                                          Restrainer restrainer, double x, double y, double z);

}  // namespace liraco
