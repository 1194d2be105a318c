#include "liraco/cost/direction_groups.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "liraco/cost/prepared_frame.hpp"
#include "liraco/geometry/rotation.hpp"
#include "liraco/occupancy/polar_point.hpp"

namespace liraco {
namespace {

struct Direction {
  double elevation_rad, azimuth_rad, range_m;
};

Direction direction_of(const PreparedFrame& frame, std::size_t i) {
  const double x = frame.x_m[i], y = frame.y_m[i], z = frame.z_m[i];  // floats: no overflow in double
  const double r2 = x * x + y * y;
  // The polynomial atan2 is within 2e-10 rad: far inside the bound's 1e-6 rad margin.
  return {fast_atan2(z, std::sqrt(r2)), fast_atan2(y, x), std::sqrt(r2 + z * z)};
}

std::vector<Direction> directions_of(const PreparedFrame& frame) {
  std::vector<Direction> out(frame.size());
  for (std::size_t i = 0; i < frame.size(); ++i) out[i] = direction_of(frame, i);
  return out;
}

// In [-1800, 1800] for elevations in [-90, 90] deg; 0 for a non-finite one (such points are
// cropped before, and would only be kept by every test).
std::int64_t elevation_bin(double elevation_rad) {
  if (!std::isfinite(elevation_rad)) return 0;
  return static_cast<std::int64_t>(
      std::floor(std::clamp(elevation_rad, -kPi / 2, kPi / 2) * (180.0 / kPi) / kGroupElevationBinDeg));
}

template <typename T>
void permute(std::vector<T>& values, const std::vector<std::uint32_t>& order) {
  if (values.empty()) return;
  std::vector<T> sorted(values.size());
  for (std::size_t i = 0; i < order.size(); ++i) sorted[i] = values[order[i]];
  values.swap(sorted);
}

float round_up(double value) {
  float f = static_cast<float>(value);
  if (static_cast<double>(f) < value) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

float round_down(double value) {
  float f = static_cast<float>(value);
  if (static_cast<double>(f) > value) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}

// Whether point `next` may join a group of points [first, ...) that spans these bounds.
struct GroupBounds {
  std::int64_t bin;
  double elevation_lo, elevation_hi, azimuth_lo, azimuth_hi, range_lo, range_hi;
  explicit GroupBounds(const Direction& d)
      : bin(elevation_bin(d.elevation_rad)),
        elevation_lo(d.elevation_rad),
        elevation_hi(d.elevation_rad),
        azimuth_lo(d.azimuth_rad),
        azimuth_hi(d.azimuth_rad),
        range_lo(d.range_m),
        range_hi(d.range_m) {}
  bool admits(const Direction& d) const {
    const double azimuth_span = std::max(azimuth_hi, d.azimuth_rad) - std::min(azimuth_lo, d.azimuth_rad);
    const double range_ratio = std::max(range_hi, d.range_m) / std::min(range_lo, d.range_m);
    return elevation_bin(d.elevation_rad) == bin && azimuth_span <= kGroupMaxAzimuthSpanDeg * kPi / 180.0 &&
           range_ratio <= kGroupMaxRangeRatio;  // false for a zero range: such a point stands alone
  }
  void add(const Direction& d) {
    elevation_lo = std::min(elevation_lo, d.elevation_rad),
    elevation_hi = std::max(elevation_hi, d.elevation_rad);
    azimuth_lo = std::min(azimuth_lo, d.azimuth_rad), azimuth_hi = std::max(azimuth_hi, d.azimuth_rad);
    range_lo = std::min(range_lo, d.range_m), range_hi = std::max(range_hi, d.range_m);
  }
};

// The bounds of points [first, end): directions within the given spans of (elevation, azimuth)
// centres, ranges in [range_lo, range_hi], the largest deskew translation.
struct SetBounds {
  double direction[3];
  double half_span_rad, half_azimuth_span_rad;
  float inverse_range_min, inverse_range_max;
  double deskew_shift_m = 0.0;  // already widened; 0 unless deskewed
};

SetBounds set_bounds(const PreparedFrame& frame, std::size_t first, std::size_t end, const double (&direction)[3],
                     double half_span_rad, double half_azimuth_span_rad, double range_lo, double range_hi) {
  SetBounds b{{direction[0], direction[1], direction[2]},
              half_span_rad,
              half_azimuth_span_rad,
              // A point at the origin gives an infinite inverse range; the test stays exact with it.
              round_down((1.0 / range_hi) * (1.0 - 1e-9)),
              round_up((1.0 / range_lo) * (1.0 + 1e-9))};
  if (!frame.deskewed()) return b;
  double shift = 0.0;
  for (std::size_t i = first; i < end; ++i) {
    const PlanarStep d = frame.deskew_step(i);
    shift = std::max(shift, std::hypot(d.tx_m, d.ty_m));
  }
  b.deskew_shift_m = shift * (1.0 + 1e-6) + 1e-6;
  return b;
}

void append_bounds(const PreparedFrame& frame, const SetBounds& b, DirectionBounds& bounds) {
  bounds.direction_x.push_back(static_cast<float>(b.direction[0]));
  bounds.direction_y.push_back(static_cast<float>(b.direction[1]));
  bounds.direction_z.push_back(static_cast<float>(b.direction[2]));
  bounds.half_span_rad.push_back(round_up(b.half_span_rad));
  bounds.half_azimuth_span_rad.push_back(round_up(b.half_azimuth_span_rad));
  bounds.inverse_range_min.push_back(b.inverse_range_min);
  bounds.inverse_range_max.push_back(b.inverse_range_max);
  if (frame.deskewed()) bounds.deskew_shift_m.push_back(round_up(b.deskew_shift_m));
}

std::uint16_t span_steps_up(double span_rad) {
  const double steps = std::ceil(span_rad / kGroupSpanUnitRad * (1.0 + 1e-12));
  if (!(steps >= 0.0 && steps <= 65535.0)) throw std::logic_error("direction groups: a span past 16 bits");
  return static_cast<std::uint16_t>(steps);
}

std::uint16_t bfloat16_up(double value) {
  std::uint32_t bits = std::bit_cast<std::uint32_t>(round_up(value));  // value >= 0: bits grow with it
  if (bits & 0xFFFFu) bits += 0x10000u;
  return static_cast<std::uint16_t>(bits >> 16);
}

PackedGroup packed_group(const SetBounds& b, std::size_t points) {
  PackedGroup g{};
  g.inverse_range_min = b.inverse_range_min;
  g.inverse_range_max = b.inverse_range_max;
  // |n.d - n.d_q| <= |n.d - n.d_c| + |d_c - d_q| for the unit axis n: the fixed point's error
  // joins the elevation half span, whose factor in the test is 1.
  double rounding_sq = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double steps = std::round(b.direction[k] * kGroupDirectionScale);
    g.direction[k] = static_cast<std::int16_t>(steps);
    rounding_sq += std::pow(b.direction[k] - steps / kGroupDirectionScale, 2);
  }
  g.half_span = span_steps_up(b.half_span_rad + std::sqrt(rounding_sq) * (1.0 + 1e-9));
  g.half_azimuth_span = span_steps_up(b.half_azimuth_span_rad);
  g.deskew_shift = bfloat16_up(b.deskew_shift_m);
  g.points = static_cast<std::uint8_t>(points);
  return g;
}

void append_group(const PreparedFrame& frame, std::size_t first, std::size_t end, const GroupBounds& b,
                  DirectionGroups& groups) {
  const double elevation = 0.5 * (b.elevation_lo + b.elevation_hi),
               azimuth = 0.5 * (b.azimuth_lo + b.azimuth_hi);
  const double direction[3] = {std::cos(elevation) * std::cos(azimuth),
                               std::cos(elevation) * std::sin(azimuth), std::sin(elevation)};
  const SetBounds bounds = set_bounds(frame, first, end, direction, 0.5 * (b.elevation_hi - b.elevation_lo),
                                      0.5 * (b.azimuth_hi - b.azimuth_lo), b.range_lo, b.range_hi);
  groups.group.push_back(packed_group(bounds, end - first));
}

void append_block(const PreparedFrame& frame, const std::vector<Direction>& directions, std::size_t first,
                  std::size_t end, DirectionGroups& groups) {
  GroupBounds b(directions[first]);
  for (std::size_t i = first + 1; i < end; ++i) b.add(directions[i]);
  const double elevation = 0.5 * (b.elevation_lo + b.elevation_hi);
  const double direction[3] = {0.0, 0.0, std::sin(elevation)};
  append_bounds(frame,
                set_bounds(frame, first, end, direction, 0.5 * (b.elevation_hi - b.elevation_lo), std::cos(elevation),
                           b.range_lo, b.range_hi),
                groups.block);
}

}  // namespace

void sort_points_by_direction(PreparedFrame& frame) {
  // One 64-bit key a point: its elevation bin, then its azimuth in 2^32 steps; the point's index
  // breaks ties, so the order is the same on every machine.
  const std::size_t n = frame.size();
  if (n >= std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("direction order: a frame of 2^32 points or more");
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Direction d = direction_of(frame, i);
    const auto bin =
        static_cast<std::uint64_t>(elevation_bin(d.elevation_rad) + (1 << 20));  // bins span +-1800
    const double turn = std::isfinite(d.azimuth_rad) ? (d.azimuth_rad + kPi) / (2.0 * kPi) : 0.0;
    const auto azimuth = static_cast<std::uint64_t>(std::clamp(turn, 0.0, 1.0) * 4294967295.0);
    keyed[i] = {(bin << 32) | azimuth, static_cast<std::uint32_t>(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = keyed[i].second;
  for (std::vector<float>* values : {&frame.x_m, &frame.y_m, &frame.z_m, &frame.weight}) permute(*values, order);
  permute(frame.deskew_times.ticks, order);
}

DirectionGroups build_direction_groups(const PreparedFrame& frame, std::size_t block_points) {
  if (block_points == 0) throw std::invalid_argument("direction groups: blocks of at least one point");
  if (frame.size() >= std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("direction groups: a frame of 2^32 points or more");
  DirectionGroups groups;
  const std::vector<Direction> directions = directions_of(frame);
  for (std::size_t block = 0; block < frame.size(); block += block_points) {
    groups.block_first_group.push_back(static_cast<std::uint32_t>(groups.size()));
    const std::size_t block_end = std::min(frame.size(), block + block_points);
    append_block(frame, directions, block, block_end, groups);
    std::size_t first = block;
    while (first < block_end) {
      GroupBounds bounds(directions[first]);
      std::size_t end = first + 1;
      for (; end < block_end && end - first < static_cast<std::size_t>(kGroupMaxPoints); ++end) {
        const Direction& d = directions[end];
        if (!bounds.admits(d)) break;
        bounds.add(d);
      }
      append_group(frame, first, end, bounds, groups);
      first = end;
    }
  }
  groups.block_first_group.push_back(static_cast<std::uint32_t>(groups.size()));
  return groups;
}

BandReach band_reach(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double tan_half_vertical,
                     double shift_m) {
  BandReach pose;
  pose.axis = R.row(2).transpose();
  pose.axis_horizontal = std::hypot(pose.axis.x(), pose.axis.y());
  pose.t_z_m = t.z();
  pose.tan_half = tan_half_vertical * (1.0 + 1e-9);
  pose.reach_m = (t.norm() + shift_m) * (1.0 + 1e-9) + 1e-9;
  pose.axis_per_step = pose.axis / kGroupDirectionScale;
  return pose;
}

}  // namespace liraco
