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
#include <bit>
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

// Bounds on the directions and ranges of sets of points, one entry per set (the blocks').
struct DirectionBounds {
  std::vector<float> direction_x, direction_y, direction_z;  // d_c
  std::vector<float> half_span_rad;                          // elevation half span
  std::vector<float> half_azimuth_span_rad;  // the azimuth's; times |n_xy| it bounds n.d's change
  std::vector<float> inverse_range_min, inverse_range_max;  // 1/m
  std::vector<float> deskew_shift_m;  // motion-compensated frames: the largest |deskew translation|
  std::size_t size() const { return half_span_rad.size(); }
  std::size_t bytes() const { return sizeof(float) * (7 * size() + deskew_shift_m.size()); }
};

// One group's bounds in 24 bytes (seven floats and a point index, 36, before): the centre
// direction in 16-bit fixed point, its rounding added to the elevation half span; the half
// spans in steps of kGroupSpanUnitRad; the deskew shift as a float's upper half (bfloat16); the
// point count instead of the first point (groups tile their block in order). Every field is
// rounded outward, so the test still only ever keeps too much.
inline constexpr double kGroupDirectionScale = 32767.0;
inline constexpr double kGroupSpanUnitRad = 1.0 / (1 << 20);
static_assert(0.5 * kGroupMaxAzimuthSpanDeg * 3.14159265358979 / 180.0 < 60000 * kGroupSpanUnitRad);
struct PackedGroup {
  float inverse_range_min, inverse_range_max;  // 1/m
  std::int16_t direction[3];                   // d_c * kGroupDirectionScale
  std::uint16_t half_span, half_azimuth_span;  // in kGroupSpanUnitRad
  std::uint16_t deskew_shift;                  // bfloat16 [m]; 0 unless the frame is deskewed
  std::uint8_t points;                         // 1 .. kGroupMaxPoints
};
static_assert(sizeof(PackedGroup) == 24);

inline float from_bfloat16(std::uint16_t bits) { return std::bit_cast<float>(std::uint32_t{bits} << 16); }

struct DirectionGroups {
  // Groups never straddle a block of the builder's `block_points` (counted from the frame's
  // start): block b holds groups [block_first_group[b], block_first_group[b + 1]), in point order.
  std::vector<std::uint32_t> block_first_group;
  std::vector<PackedGroup> group;
  // Each block as a whole, over every azimuth: for a fixed elevation t, n.d lies within
  // n_z sin t +- |n_xy| cos t, so d_c = (0, 0, sin t_c) and an azimuth "half span" of cos t_c
  // give the same test, and a block far from the band is dropped before its groups are tried.
  DirectionBounds block;
  std::size_t size() const { return group.size(); }
  std::size_t bytes() const {
    return sizeof(std::uint32_t) * block_first_group.size() + sizeof(PackedGroup) * group.size() + block.bytes();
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
  Eigen::Vector3d axis_per_step;  // axis / kGroupDirectionScale: n.d_c from PackedGroup::direction
};

BandReach band_reach(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double tan_half_vertical,
                     double shift_m);

// False only when no point whose direction is within `spread` of n.d_c (already widened for
// rounding) and whose inverse range is in [w_lo, w_hi] can lie in the band under the pose.
inline bool may_reach_band(double centre, double spread, double shift_m, double w_lo, double w_hi,
                           const BandReach& pose) {
  const double reach = pose.reach_m + shift_m;
  const double k = pose.tan_half;
  const double above = pose.t_z_m - k * reach, below = pose.t_z_m + k * reach;
  const bool all_above = (centre - spread + w_lo * above > k) & (centre - spread + w_hi * above > k);
  const bool all_below = (centre + spread + w_lo * below < -k) & (centre + spread + w_hi * below < -k);
  return !(all_above | all_below);
}

// False only when no point of set g can lie in the (widened) band under the pose.
inline bool may_reach_band(const DirectionBounds& bounds, std::size_t g, const BandReach& pose) {
  const double centre = pose.axis.x() * bounds.direction_x[g] + pose.axis.y() * bounds.direction_y[g] +
                        pose.axis.z() * bounds.direction_z[g];
  const double spread =
      (bounds.half_span_rad[g] + pose.axis_horizontal * bounds.half_azimuth_span_rad[g]) * (1.0 + 1e-6) +
      1e-6;
  return may_reach_band(centre, spread, bounds.deskew_shift_m.empty() ? 0.0 : bounds.deskew_shift_m[g],
                        bounds.inverse_range_min[g], bounds.inverse_range_max[g], pose);
}

inline bool may_reach_band(const PackedGroup& group, const BandReach& pose) {
  const double centre = pose.axis_per_step.x() * group.direction[0] + pose.axis_per_step.y() * group.direction[1] +
                        pose.axis_per_step.z() * group.direction[2];
  const double spread = (group.half_span + pose.axis_horizontal * group.half_azimuth_span) *
                            (kGroupSpanUnitRad * (1.0 + 1e-6)) + 1e-6;
  return may_reach_band(centre, spread, from_bfloat16(group.deskew_shift), group.inverse_range_min,
                        group.inverse_range_max, pose);
}

}  // namespace liraco
