#pragma once
// The LiDAR points of a frame in direction order (elevation in bins of 0.05 deg, then azimuth,
// in the LiDAR frame), cut into groups of neighbouring directions and similar ranges, so the
// cost kernel can drop every group that cannot reach the radar's height band without reading
// its points. Most points lie far from the band; reading and testing each of them was most of
// an evaluation, and the memory traffic limited two threads.
//
// A group is bounded by its centre direction d_c, the half spans of its elevation and azimuth,
// and the interval of its inverse ranges w = 1/|p|. For a point p = d / w and the pose
// q = R p + t: the band needs |q_z| <= tan(a) (|q| + shift) <= tan(a) (|p| + L), L = |t| + shift
// (shift: how far a motion-compensated frame moves its points or frusta in the plane). Divided
// by |p|: |n.d + t_z w| <= tan(a) (1 + L w), n the radar's z axis in the LiDAR frame. n.d lies
// within n.d_c +- (elevation half span + |n_xy| azimuth half span) (the gradient of n.d is at
// most 1 along elevation and |n_xy| along azimuth), and the bounds are linear in w, so testing
// both ends of the w interval decides for the whole group. The test only ever keeps too much.
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace liraco {

struct PreparedFrame;

inline constexpr double kGroupElevationBinDeg = 0.05;
inline constexpr double kGroupMaxAzimuthSpanDeg = 4.0;
inline constexpr double kGroupMaxRangeRatio = 1.5;
inline constexpr int kGroupMaxPoints = 32;

// Reorders the frame's points (and their weights and deskews) into direction order. The cost is
// a sum over points, so only its rounding depends on the order.
void sort_points_by_direction(PreparedFrame& frame);

// Bounds on the directions and ranges of sets of points, one entry per set.
struct DirectionBounds {
  std::vector<float> direction_x, direction_y, direction_z;  // d_c
  std::vector<float> half_span_rad;                          // elevation half span
  std::vector<float> half_azimuth_span_rad;  // the azimuth's; times |n_xy| it bounds n.d's change
  std::vector<float> inverse_range_min, inverse_range_max;  // 1/m
  std::vector<float> deskew_shift_m;  // motion-compensated frames: the largest |deskew translation|
  std::size_t size() const { return half_span_rad.size(); }
  std::size_t bytes() const { return sizeof(float) * (7 * size() + deskew_shift_m.size()); }
};

struct DirectionGroups {
  // Groups never straddle a block of the builder's `block_points` (counted from the frame's
  // start): block b holds groups [block_first_group[b], block_first_group[b + 1]).
  std::vector<std::uint32_t> block_first_group;
  std::vector<std::uint32_t> first_point;  // group g is points [first_point[g], first_point[g + 1])
  DirectionBounds group;
  // Each block as a whole, over every azimuth: for a fixed elevation t, n.d lies within
  // n_z sin t +- |n_xy| cos t, so d_c = (0, 0, sin t_c) and an azimuth "half span" of cos t_c
  // give the same test, and a block far from the band is dropped before its groups are tried.
  DirectionBounds block;
  std::size_t size() const { return group.size(); }
  std::size_t bytes() const {
    return sizeof(std::uint32_t) * (block_first_group.size() + first_point.size()) + group.bytes() + block.bytes();
  }
};

// Groups of consecutive points of a frame already in direction order (any order is correct,
// direction order makes the groups tight).
DirectionGroups build_direction_groups(const PreparedFrame& frame, std::size_t block_points);

// What the group test needs of one pose (LiDAR to radar frame R, t).
struct BandReach {
  Eigen::Vector3d axis;          // n: the radar's z axis in the LiDAR frame (R's third row)
  double axis_horizontal = 0.0;  // |n_xy|
  double t_z_m = 0.0;
  double tan_half = 0.0;  // tan(a), widened by 1e-9 relative for rounding
  double reach_m = 0.0;   // L without a group's own deskew shift
};

BandReach band_reach(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double tan_half_vertical,
                     double shift_m);

// False only when no point of set g can lie in the (widened) band under the pose.
inline bool may_reach_band(const DirectionBounds& bounds, std::size_t g, const BandReach& pose) {
  const double centre = pose.axis.x() * bounds.direction_x[g] + pose.axis.y() * bounds.direction_y[g] +
                        pose.axis.z() * bounds.direction_z[g];
  const double spread =
      (bounds.half_span_rad[g] + pose.axis_horizontal * bounds.half_azimuth_span_rad[g]) * (1.0 + 1e-6) +
      1e-6;
  const double reach = pose.reach_m + (bounds.deskew_shift_m.empty() ? 0.0 : bounds.deskew_shift_m[g]);
  const double k = pose.tan_half;
  const double above = pose.t_z_m - k * reach, below = pose.t_z_m + k * reach;
  const double w_lo = bounds.inverse_range_min[g], w_hi = bounds.inverse_range_max[g];
  const bool all_above = (centre - spread + w_lo * above > k) & (centre - spread + w_hi * above > k);
  const bool all_below = (centre + spread + w_lo * below < -k) & (centre + spread + w_hi * below < -k);
  return !(all_above | all_below);
}

}  // namespace liraco
