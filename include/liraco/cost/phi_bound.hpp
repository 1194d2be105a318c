#pragma once
// An upper bound of phi over an axis-aligned box of xi, for branch-and-bound (docs/design.md,
// "Certified optimum"). With the rotation within angle theta of the box centre's (theta is at
// most the sum of the three angle half-widths: R = R_nom Rz Ry Rx and the rotation distance is
// bi-invariant) and the translation within |w_t|, a LiDAR point p moves at most
// rho = 2 sin(theta / 2) |p| + |w_t| from where the centre puts it; in height only roll, pitch
// and t_z move it when the mount keeps the vertical axis. There, along its range it moves less:
// yaw turns it about the LiDAR, nearly across the radar's line of sight, and the translation box
// projects onto the range's direction. Its best possible score is then the restrainer's largest
// value over its height reach times the largest cell weight over its range x azimuth reach (a
// max-pooled pyramid answers that in O(1)). Frames with a LiDAR time offset move by a planar
// rigid motion, which keeps the ball a ball and turns the box's axes. Motion-compensated frames:
// the deskew is a planar rigid motion too, and each row that can hold the point is tested in its
// own posed frame (the rows of the segments of near-equal poses that can hold it).
#include <cstdint>
#include <vector>

#include "liraco/cost/cost_function.hpp"
#include "liraco/geometry/extrinsic.hpp"
#include "liraco/occupancy/weight_pyramid.hpp"

namespace liraco {

// A posed frame's row poses, how far they move, and the rows cut into segments of consecutive
// rows whose poses are within a few centimetres and a fraction of a degree of their first row's
// (the Navtech stamps rows in packets; smooth drives give short segments): a point is placed once
// per segment that can hold it, then tested in the few rows there that can.
struct PosedRows {
  const std::vector<RowPose>* poses = nullptr;
  double max_shift_m = 0.0, max_turn_rad = 0.0;  // the farthest any row is moved and turned
  struct Segment {
    int first_row = 0, last_row = 0;
    double deviation_rad = 0.0, deviation_m = 0.0;   // the rows' largest turn and shift from the first's
    double turn_rad = 0.0, shift_m = 0.0;            // the rows' largest turn and shift from the reference
    double centre_rad = 0.0, half_extent_rad = 0.0;  // the rows' azimuth intervals in their frames
  };
  std::vector<Segment> segments;  // empty: the azimuths are not regular
  std::vector<int> segment_of_row;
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
  // The cost over the points kept: phi itself inside the box restricted to (the others score
  // nothing there), and never above it outside.
  CostFunction cost_of_kept_points() const;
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
  // Where the mount keeps the vertical axis, also the parts of the sideways reach: yaw's arc
  // about the LiDAR, roll and pitch's chord, the translation box (directional).
  struct Reach {
    double chord_horizontal = 0.0, horizontal_m = 0.0, chord_vertical = 0.0, vertical_m = 0.0;
    bool directional = false;
    double yaw_chord = 0.0, yaw_sin_half = 0.0, tilt_chord = 0.0, wx_m = 0.0, wy_m = 0.0;
  };
  static Reach reach_of(const Xi& half_width, const MountRotation& mount);
  // Per frame at the box's centre: the transform, and its turn about the vertical beyond the
  // extrinsic's (a LiDAR time offset's motion) as (cos, sin).
  struct FramePoses {
    std::vector<Eigen::Matrix3d> R;
    std::vector<Eigen::Vector3d> t;
    std::vector<Eigen::Vector2d> turn;
  };

  // The block's bound; `reaching` (may be null) gets the points that can score.
  double block_bound(const Block& block, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                     const Eigen::Vector2d& turn, const Reach& reach, std::vector<std::uint32_t>* reaching) const;
  void frame_poses(const Xi& centre, const MountRotation& mount, FramePoses& poses) const;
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
