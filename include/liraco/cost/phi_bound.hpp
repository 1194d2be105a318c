#pragma once
// An upper bound of phi over an axis-aligned box of xi, for branch-and-bound (docs/design.md,
// "Certified optimum"). With the rotation within angle theta of the box centre's (theta is at
// most the sum of the three angle half-widths: R = R_nom Rz Ry Rx and the rotation distance is
// bi-invariant) and the translation within |w_t|, a LiDAR point p moves at most
// rho = 2 sin(theta / 2) |p| + |w_t| from where the centre puts it; in height only roll, pitch
// and t_z move it when the mount keeps the vertical axis. Its best possible score is
// then the restrainer's largest value over that ball's height reach times the largest cell
// weight over the ball's range x azimuth reach (a max-pooled pyramid answers that in O(1)).
// Frames with a LiDAR time offset move by a rigid motion, which keeps the ball a ball. Motion-
// compensated frames: the deskew is a planar rigid motion too, and each row that can hold the
// point is tested in its own posed frame (the rows near where the point's row-frame azimuth
// crosses the row's, found by a few fixed-point steps; all rows where the poses turn too fast).
#include <cstdint>
#include <vector>

#include "liraco/cost/cost_function.hpp"
#include "liraco/geometry/extrinsic.hpp"
#include "liraco/occupancy/weight_pyramid.hpp"

namespace liraco {

// A posed frame's row poses and how far they move: in all, and from one row to the next.
struct PosedRows {
  const std::vector<RowPose>* poses = nullptr;
  double max_shift_m = 0.0, max_turn_rad = 0.0;  // the farthest any row is moved and turned
  double max_step_m = 0.0, max_step_rad = 0.0;    // from one row to the next
  std::vector<int> group;  // per row: runs of rows with one pose share a number
};

class PhiUpperBound {
 public:
  // Throws std::invalid_argument when the cost's objective is not phi.
  explicit PhiUpperBound(const CostFunction& cost);
  // At least phi at every xi with |xi_k - centre_k| <= half_width_k (deg / m; 0: held).
  double over_box(const Xi& centre, const Xi& half_width, const MountRotation& mount) const;
  // Keeps only the points that can score anywhere in this box: every later bound then holds for
  // boxes inside it (and is cheaper: most points never reach the band). Returns the points kept.
  std::size_t restrict_to(const Xi& centre, const Xi& half_width, const MountRotation& mount);
  // The mean distance from the LiDAR of the points kept (what an angle's reach scales with).
  double mean_active_range_m() const;
  // Why an objective cannot be bounded this way, or "" when it can.
  static const char* refusal(Objective objective);
  // Throws std::invalid_argument with that reason, named for --certify.
  static void check_boundable(Objective objective);

 private:
  struct Block {
    std::size_t frame, begin, end;
  };
  // How far a point at |p| from the LiDAR can move: chord * |p| + metres, sideways and in height.
  struct Reach {
    double chord_horizontal = 0.0, horizontal_m = 0.0, chord_vertical = 0.0, vertical_m = 0.0;
  };
  static Reach reach_of(const Xi& half_width, const MountRotation& mount);

  // The block's bound; `reaching` (may be null) gets the points that can score.
  double block_bound(const Block& block, const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const Reach& reach,
                     std::vector<std::uint32_t>* reaching) const;
  void frame_poses(const Xi& centre, const MountRotation& mount, std::vector<Eigen::Matrix3d>& R,
                   std::vector<Eigen::Vector3d>& t) const;
  void make_blocks();

  const CostFunction& cost_;
  std::vector<WeightPyramid> pyramids_;  // per sweep
  std::vector<const WeightPyramid*> pyramid_of_frame_;
  std::vector<PosedRows> posed_rows_;  // per frame (poses null: as recorded)
  std::vector<std::vector<float>> norm_m_;  // per frame and point: |p| in the LiDAR frame
  std::vector<std::vector<std::uint32_t>> active_;  // per frame: the points that can score
  std::vector<Block> blocks_;  // over the active points
};

}  // namespace liraco
