#include "liraco/cost/phi_bound.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "liraco/geometry/rotation.hpp"
#include "liraco/occupancy/polar_point.hpp"

namespace liraco {
namespace {

// Small enough that a few thousand points that can score still spread over the threads.
constexpr std::size_t kBoundBlockPoints = 1024;
// How far a segment's rows may be from its first row's pose.
constexpr double kSegmentDeviationM = 0.02, kSegmentDeviationRad = 5e-4;
// Slack on every reach, far above the rounding of double transforms and fast_atan2's 2e-10 rad
// at any range the radar sees.
constexpr double kSlackM = 1e-6;

// The restrainer's largest value over heights |z| >= z_min in frusta no taller than 2 half_max
// and no shorter than 2 half_min: the parabola, the box and the authors' form fall with |z| / h.
double restrainer_upper(Restrainer restrainer, double z_min, double half_min, double half_max) {
  if (restrainer == Restrainer::kPaper) {
    const double g = kPaperRestrainerGuard, h = 2.0 * half_min;
    return 1.0 / (2.0 * g * g * (1.0 - g) * (1.0 - g) * h * h);
  }
  return restrainer_value(restrainer, std::min(z_min, half_max), half_max);
}

struct RowSpan {
  int first[2] = {0, 0}, last[2] = {-1, -1};
  int count = 0;
};

// The rows whose azimuth interval [lower + k sp, lower + k sp + dB_H) meets the azimuths within
// delta of `azimuth` (k sp <= hi and k sp + dB_H > lo), wrapped into at most two spans.
RowSpan rows_within(const OccupancyGrid& grid, double azimuth_rad, double delta_rad) {
  RowSpan span;
  const int rows = grid.num_rows;
  if (!grid.regular_azimuths || delta_rad >= kPi) {
    span.first[0] = 0, span.last[0] = rows - 1, span.count = 1;
    return span;
  }
  double past = azimuth_rad - delta_rad - grid.first_row_lower_rad;
  past -= 2.0 * kPi * std::floor(past / (2.0 * kPi));
  const double beam = 2.0 * grid.half_horizontal_rad;
  const long first = static_cast<long>(std::floor((past - beam) * grid.inverse_azimuth_spacing)) + 1;
  const long last = static_cast<long>(std::floor((past + 2.0 * delta_rad) * grid.inverse_azimuth_spacing));
  if (last < first) return span;  // between two rows' beams
  if (last - first + 1 >= rows) {
    span.first[0] = 0, span.last[0] = rows - 1, span.count = 1;
    return span;
  }
  const long start = ((first % rows) + rows) % rows;
  const long length = last - first + 1;
  if (start + length <= rows) {
    span.first[0] = static_cast<int>(start), span.last[0] = static_cast<int>(start + length - 1), span.count = 1;
  } else {
    span.first[0] = static_cast<int>(start), span.last[0] = rows - 1;
    span.first[1] = 0, span.last[1] = static_cast<int>(start + length - 1 - rows), span.count = 2;
  }
  return span;
}

// Small rectangles straight from the grid's packed codes (they stay in cache; the pyramid's
// levels do not), larger ones from the pyramid.
float largest_weight(const OccupancyGrid& grid, const WeightPyramid& pyramid, int row_first, int row_last, int bin_first,
                     int bin_last) {
  constexpr int kDirectCells = 8;
  if ((row_last - row_first + 1) * (bin_last - bin_first + 1) > kDirectCells)
    return pyramid.max_weight(row_first, row_last, bin_first, bin_last);
  float weight = 0.0f;
  for (int row = row_first; row <= row_last; ++row)
    for (int bin = bin_first; bin <= bin_last; ++bin) weight = std::max(weight, grid.weight_at(row, bin));
  return weight;
}

int bin_at(const OccupancyGrid& grid, double r) {
  const double u = (r - grid.range.offset_m) * grid.inverse_resolution - grid.range.bin_centre_fraction + 0.5;
  if (u < -1e9) return -1000000000;
  if (u > 1e9) return 1000000000;
  return static_cast<int>(std::floor(u));
}

// How far a point can be from where the box's centre puts it: rho sideways, and the least |z|
// it can reach; and, where the mount keeps the vertical axis, how far along a given horizontal
// direction (a range's reach, much shorter than rho for a yaw box: yaw turns the point about
// the LiDAR, nearly across the radar's line of sight).
struct PointReach {
  double rho, z_min;
  bool directional = false;
  double ux = 0.0, uy = 0.0, u_norm = 0.0;  // the point from the LiDAR (horizontal, final frame)
  double cos_a = 1.0, sin_a = 0.0;          // the rotation from the extrinsic's frame to the final one
  double tilt_m = 0.0;                      // roll and pitch's reach, chord x |p|
  double yaw_chord = 0.0, yaw_sin_half = 0.0, wx_m = 0.0, wy_m = 0.0;

  // The displacement's largest component along the unit horizontal direction (ex, ey).
  double along(double ex, double ey) const {
    if (!directional) return rho;
    // The yaw arc (R_yaw - I) u: 2 sin(w/2) |u| |sin(beta + d/2)|, beta between u and e.
    const double cross = std::abs(ux * ey - uy * ex);
    const double arc = yaw_chord * std::min(cross + u_norm * yaw_sin_half, u_norm);
    // The translation box, in the extrinsic's axes.
    const double ex_box = cos_a * ex + sin_a * ey, ey_box = -sin_a * ex + cos_a * ey;
    const double box = std::abs(ex_box) * wx_m + std::abs(ey_box) * wy_m;
    return std::min(arc + tilt_m + box + kSlackM, rho);
  }
  // The horizontal ranges reachable from range r along the direction (ex, ey): the component
  // along it within +-D and the rest within rho.
  void range_interval(double r, double ex, double ey, double& r_low, double& r_high) const {
    const double d = along(ex, ey);
    r_low = std::max(r - d, 0.0);
    r_high = std::min(r + rho, std::sqrt((r + d) * (r + d) + rho * rho));
  }
};

double asin_upper(double ratio) {  // asin(x) <= x / sqrt(1 - x^2)
  return ratio >= 0.5 ? (ratio >= 1.0 ? kPi : std::asin(ratio)) : ratio / std::sqrt(1.0 - ratio * ratio);
}

// The restrainer's bound times the cell weight's for the rows given, at horizontal range r; 0
// when no reachable point lies in the band and the range limits.
// (ex, ey): the unit direction of the range in the final frame.
template <typename Weight>
double score_upper(const OccupancyGrid& grid, Restrainer restrainer, double r, double ex, double ey,
                   const PointReach& reach, const Weight& weight_of_bins) {
  const double tan_half = grid.tan_half_vertical;
  double r_low = 0.0, r_high = 0.0;
  reach.range_interval(r, ex, ey, r_low, r_high);
  if (reach.z_min > r_high * tan_half) return 0.0;
  const int bin_first = std::max(bin_at(grid, r_low), grid.min_bin);
  const int bin_last = std::min(bin_at(grid, r_high), grid.max_bin);
  if (bin_first > bin_last) return 0.0;
  const float weight = weight_of_bins(bin_first, bin_last);
  if (weight == 0.0f) return 0.0;
  return weight * restrainer_upper(restrainer, reach.z_min, std::max(r_low, grid.min_range_edge_m()) * tan_half,
                                   r_high * tan_half);
}

double turn_of(const RowPose& pose) { return std::atan2(pose.sin_theta, pose.cos_theta); }

// The rows cut into segments whose poses stay within kSegmentDeviation* of their first row's.
PosedRows posed_rows_of(const PosedFrustaIndex& posed, const OccupancyGrid& grid) {
  PosedRows rows;
  rows.poses = &posed.row_poses();
  const auto& poses = *rows.poses;
  rows.max_shift_m = posed.max_shift_m();
  for (const RowPose& pose : poses) rows.max_turn_rad = std::max(rows.max_turn_rad, std::abs(turn_of(pose)));
  if (!grid.regular_azimuths) return rows;
  const double spacing = grid.azimuth_spacing_rad, beam = 2.0 * grid.half_horizontal_rad;
  rows.segment_of_row.resize(poses.size());
  for (int first = 0; first < static_cast<int>(poses.size());) {
    PosedRows::Segment segment;
    segment.first_row = segment.last_row = first;
    const RowPose& base = poses[first];
    for (int k = first; k < static_cast<int>(poses.size()); ++k) {
      const double turn =
          std::abs(std::atan2(poses[k].sin_theta * base.cos_theta - poses[k].cos_theta * base.sin_theta,
                              poses[k].cos_theta * base.cos_theta + poses[k].sin_theta * base.sin_theta));
      const double shift = std::hypot(poses[k].tx_m - base.tx_m, poses[k].ty_m - base.ty_m);
      if (turn > kSegmentDeviationRad || shift > kSegmentDeviationM) break;
      segment.last_row = k;
      segment.deviation_rad = std::max(segment.deviation_rad, turn);
      segment.deviation_m = std::max(segment.deviation_m, shift);
      segment.turn_rad = std::max(segment.turn_rad, std::abs(turn_of(poses[k])));
      segment.shift_m = std::max(segment.shift_m, std::hypot(poses[k].tx_m, poses[k].ty_m));
      rows.segment_of_row[k] = static_cast<int>(rows.segments.size());
    }
    segment.centre_rad = grid.first_row_lower_rad + 0.5 * (segment.first_row + segment.last_row) * spacing + 0.5 * beam;
    segment.half_extent_rad = 0.5 * ((segment.last_row - segment.first_row) * spacing + beam);
    rows.segments.push_back(segment);
    first = segment.last_row + 1;
  }
  return rows;
}

// Calls visit(row) for the rows of [first, last] whose azimuth intervals [lower + k sp, lower +
// k sp + beam) meet the azimuths within delta of `azimuth`, as rows_within does without its
// modulo (5% of a compensated certificate when every segment used it); the azimuth is
// taken once as it lies and once a turn either side, so a span across the seam loses none.
template <typename Visit>
void visit_rows_within(const OccupancyGrid& grid, int first, int last, double azimuth_rad, double delta_rad,
                       const Visit& visit) {
  if (delta_rad >= 0.5 * kPi) {
    for (int row = first; row <= last; ++row) visit(row);
    return;
  }
  const double past = azimuth_past_rad(azimuth_rad, grid.first_row_lower_rad);  // in [0, 2 pi)
  const double beam = 2.0 * grid.half_horizontal_rad;
  for (const double turn : {-2.0 * kPi, 0.0, 2.0 * kPi}) {
    // The rows lie in [0, 2 pi + beam - spacing): a turn either side matters only near its ends.
    if ((turn > 0.0 && past - delta_rad - beam >= 0.0) || (turn < 0.0 && past + delta_rad < 2.0 * kPi)) continue;
    const double at = past + turn;
    const double per_row = grid.inverse_azimuth_spacing;
    const int lo = std::max(first, static_cast<int>(std::floor((at - delta_rad - beam) * per_row)) + 1);
    const int hi = std::min(last, static_cast<int>(std::floor((at + delta_rad) * per_row)));
    for (int row = lo; row <= hi; ++row) visit(row);
  }
}

// A row's azimuth interval in its own frame holds the point's azimuth there, which is within
// turn + asin(shift / r) of its reference-frame one (turn and shift the row pose's): over the
// sweep's largest, the candidate rows are one span about the reference azimuth, and a segment
// among them is dismissed with its own largest (asin x <= pi x / 2 there: no transform). The rest
// place the point once in their first row's frame; their other rows are within the segment's
// deviation of that, so only the rows whose intervals meet that reach are tested, each exactly in
// its own frame, as the posed index scores it.
template <typename ScoreInRow>
double segments_score_upper(const OccupancyGrid& grid, const PosedRows& posed, double x, double y,
                            const PointReach& reach, const ScoreInRow& score_in_row) {
  const auto& poses = *posed.poses;
  const double r_ref = std::sqrt(x * x + y * y), azimuth = fast_atan2(y, x);
  const double angle_slack = 1e-9;  // fast_atan2's error, and the rounding of the transforms
  const auto reach_from = [&](double r, double shift_m, double turn_rad) {
    if (r - shift_m - reach.rho <= 0.0) return kPi;
    return turn_rad + asin_upper(shift_m / r) + asin_upper(reach.rho / (r - shift_m)) + angle_slack;
  };
  const RowSpan candidates = rows_within(grid, azimuth, reach_from(r_ref, posed.max_shift_m, posed.max_turn_rad));
  // No reached point comes nearer than r_low to any row's origin.
  const double r_low = r_ref - posed.max_shift_m - reach.rho;
  const double half_pi_per_r = r_low > 0.0 ? 0.5 * kPi / r_low : 0.0;
  double best = 0.0;
  for (int c = 0; c < candidates.count; ++c) {
    const int first_candidate = candidates.first[c], last_candidate = candidates.last[c];
    for (int s = posed.segment_of_row[first_candidate]; s <= posed.segment_of_row[last_candidate]; ++s) {
      const PosedRows::Segment& segment = posed.segments[s];
      if (r_low > 0.0) {
        const double moved = segment.turn_rad + half_pi_per_r * (segment.shift_m + reach.rho);
        const double off = std::abs(wrap_angle_rad(azimuth - segment.centre_rad));
        if (off > segment.half_extent_rad + moved + angle_slack) continue;
      }
      const RowPose::Planar q = poses[segment.first_row].into_row(x, y);
      const double r = std::sqrt(q.x * q.x + q.y * q.y);
      // Every row of the segment puts the point at least r - deviation from its origin.
      const double r_row_low = r - segment.deviation_m;
      const double row_reach = r_row_low > reach.rho ? asin_upper(reach.rho / r_row_low) : kPi;
      visit_rows_within(grid, std::max(segment.first_row, first_candidate), std::min(segment.last_row, last_candidate),
                        fast_atan2(q.y, q.x), reach_from(r, segment.deviation_m, segment.deviation_rad),
                        [&](int row) { best = std::max(best, score_in_row(row, row_reach)); });
    }
  }
  return best;
}

// The point's best score over the rows that can hold it, each tested in its own posed frame.
double posed_score_upper(const OccupancyGrid& grid, const WeightPyramid& pyramid, const PosedRows& posed,
                         Restrainer restrainer, double x, double y, const PointReach& reach) {
  const auto& poses = *posed.poses;
  // `delta`: at least the reach's angle seen from the row's origin, asin(rho / r).
  const auto score_in_row = [&](int row, double delta) {
    const RowPose::Planar q = poses[row].into_row(x, y);
    const double r = std::sqrt(q.x * q.x + q.y * q.y);
    const double off = std::abs(wrap_angle_rad(fast_atan2(q.y, q.x) - grid.row_centre_rad[row]));
    if (off > grid.half_horizontal_rad + delta + 1e-9) return 0.0;
    // The range's direction in the reference frame is the point's from the row's origin.
    const double ex = r > 0.0 ? (x - poses[row].tx_m) / r : 1.0, ey = r > 0.0 ? (y - poses[row].ty_m) / r : 0.0;
    return score_upper(grid, restrainer, r, ex, ey, reach,
                       [&](int b0, int b1) { return largest_weight(grid, pyramid, row, row, b0, b1); });
  };
  if (!posed.segments.empty()) return segments_score_upper(grid, posed, x, y, reach, score_in_row);
  double best = 0.0;  // azimuths not regular: every row
  for (int row = 0; row < grid.num_rows; ++row) {
    const RowPose::Planar q = poses[row].into_row(x, y);
    const double r = std::sqrt(q.x * q.x + q.y * q.y);
    best = std::max(best, score_in_row(row, r > reach.rho ? asin_upper(reach.rho / r) : kPi));
  }
  return best;
}

}  // namespace

const char* PhiUpperBound::refusal(Objective objective) {
  switch (objective) {
    case Objective::kPhi:
      return "";
    case Objective::kNormalised:
      return "the normalised cost is a ratio whose denominator falls as points leave the band: a per-point bound "
             "does not hold for it";
    case Objective::kCoverage:
      return "the coverage objective saturates per cell and penalises empty cells: a per-point bound does not hold "
             "for it";
  }
  return "unknown objective";
}

void PhiUpperBound::check_boundable(Objective objective) {
  const char* why = refusal(objective);
  if (*why) throw std::invalid_argument(std::string("--certify bounds phi only: ") + why);
}

PhiUpperBound::PhiUpperBound(const CostFunction& cost) : cost_(cost) {
  check_boundable(cost.options().objective);
  const auto& frames = cost.frames();
  norm_m_.resize(frames.size());
  active_.resize(frames.size());
  posed_rows_.resize(frames.size());
  std::vector<const OccupancyGrid*> grids;
  for (const PreparedFrame& frame : frames)
    if (std::find(grids.begin(), grids.end(), frame.grid.get()) == grids.end()) grids.push_back(frame.grid.get());
  pyramids_.reserve(grids.size());  // one per sweep: a compensated sweep's scans share it
  for (const OccupancyGrid* grid : grids) pyramids_.emplace_back(*grid);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const PreparedFrame& frame = frames[f];
    pyramid_of_frame_.push_back(&pyramids_[std::find(grids.begin(), grids.end(), frame.grid.get()) - grids.begin()]);
    if (frame.posed) posed_rows_[f] = posed_rows_of(*frame.posed, *frame.grid);
    auto& norms = norm_m_[f];
    norms.resize(frame.size());
    for (std::size_t i = 0; i < frame.size(); ++i)
      norms[i] = static_cast<float>(std::sqrt(double(frame.x_m[i]) * frame.x_m[i] + double(frame.y_m[i]) * frame.y_m[i] +
                                              double(frame.z_m[i]) * frame.z_m[i]));
    active_[f].resize(frame.size());
    for (std::size_t i = 0; i < frame.size(); ++i) active_[f][i] = static_cast<std::uint32_t>(i);
  }
  make_blocks();
}

void PhiUpperBound::make_blocks() {
  blocks_.clear();
  for (std::size_t f = 0; f < active_.size(); ++f)
    for (std::size_t begin = 0; begin < active_[f].size(); begin += kBoundBlockPoints)
      blocks_.push_back({f, begin, std::min(active_[f].size(), begin + kBoundBlockPoints)});
}

double PhiUpperBound::block_bound(const Block& block, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                  const Eigen::Vector2d& turn, const Reach& reach,
                                  std::vector<std::uint32_t>* reaching) const {
  const PreparedFrame& frame = cost_.frames()[block.frame];
  const std::vector<std::uint32_t>& active = active_[block.frame];
  const OccupancyGrid& grid = *frame.grid;
  const WeightPyramid& pyramid = *pyramid_of_frame_[block.frame];
  const std::vector<float>& norms = norm_m_[block.frame];
  const Restrainer restrainer = cost_.options().restrainer;
  const bool posed = frame.posed != nullptr;
  double sum = 0.0;
  for (std::size_t a = block.begin; a < block.end; ++a) {
    const std::uint32_t i = active[a];
    // u: the point from the LiDAR; p: where the box's centre puts it; both after the deskew, a
    // planar rigid motion (the ball stays a ball, heights stay).
    Eigen::Vector3d u = R * Eigen::Vector3d(frame.x_m[i], frame.y_m[i], frame.z_m[i]);
    Eigen::Vector3d p = u + t;
    double cos_a = turn.x(), sin_a = turn.y();  // from the extrinsic's axes to the final ones
    if (posed) {
      const PlanarStep d = frame.deskew_step(i);
      p = Eigen::Vector3d(d.c * p.x() - d.s * p.y() + d.tx_m, d.s * p.x() + d.c * p.y() + d.ty_m, p.z());
      u = Eigen::Vector3d(d.c * u.x() - d.s * u.y(), d.s * u.x() + d.c * u.y(), u.z());
      const double c = cos_a * d.c - sin_a * d.s, s = sin_a * d.c + cos_a * d.s;
      cos_a = c, sin_a = s;
    }
    const double norm = (1.0 + 1e-6) * norms[i];  // |p| was rounded to float
    PointReach point;
    point.rho = reach.chord_horizontal * norm + reach.horizontal_m + kSlackM;
    point.z_min = std::max(std::abs(p.z()) - (reach.chord_vertical * norm + reach.vertical_m + kSlackM), 0.0);
    if (reach.directional) {
      point.directional = true;
      point.ux = u.x(), point.uy = u.y();
      point.u_norm = (1.0 + 1e-9) * std::sqrt(u.x() * u.x() + u.y() * u.y());
      point.cos_a = cos_a, point.sin_a = sin_a;
      point.tilt_m = reach.tilt_chord * norm;
      point.yaw_chord = reach.yaw_chord, point.yaw_sin_half = reach.yaw_sin_half;
      point.wx_m = reach.wx_m, point.wy_m = reach.wy_m;
    }
    double score = 0.0;
    if (posed) {
      score = posed_score_upper(grid, pyramid, posed_rows_[block.frame], restrainer, p.x(), p.y(), point);
    } else {
      const double r = std::sqrt(p.x() * p.x() + p.y() * p.y());
      const RowSpan rows = rows_within(grid, fast_atan2(p.y(), p.x()), r > 0.0 ? asin_upper(point.rho / r) : kPi);
      const double ex = r > 0.0 ? p.x() / r : 1.0, ey = r > 0.0 ? p.y() / r : 0.0;
      score = score_upper(grid, restrainer, r, ex, ey, point, [&](int b0, int b1) {
        float weight = 0.0f;
        for (int s = 0; s < rows.count; ++s)
          weight = std::max(weight, largest_weight(grid, pyramid, rows.first[s], rows.last[s], b0, b1));
        return weight;
      });
    }
    if (score == 0.0) continue;
    sum += (frame.weight.empty() ? 1.0 : double(frame.weight[i])) * score;
    if (reaching) reaching->push_back(i);
  }
  return sum;
}

PhiUpperBound::Reach PhiUpperBound::reach_of(const Xi& half_width, const MountRotation& mount) {
  // With the mount keeping the vertical axis vertical (every quarter-turn mount), yaw turns points
  // about the radar's vertical axis and t_x, t_y move them sideways: only roll, pitch and t_z
  // change heights (R = R_nom Rz(yaw) Q(roll, pitch), so z = +-(Q p)_z + t_z).
  const bool vertical_kept = std::abs(std::abs(mount.R(2, 2)) - 1.0) < 1e-12;
  double all = 0.0, tilt = 0.0;
  for (int k = 0; k < 3; ++k) all += deg_to_rad(std::abs(half_width[k]));
  for (int k = 0; k < 2; ++k) tilt += deg_to_rad(std::abs(half_width[k]));
  const auto chord = [](double angle) { return 2.0 * std::sin(0.5 * std::min(angle, kPi)); };
  const double wx = half_width[3], wy = half_width[4], wz = std::abs(half_width[5]);
  Reach reach;
  reach.chord_horizontal = chord(all);
  reach.chord_vertical = vertical_kept ? chord(tilt) : chord(all);
  reach.horizontal_m = vertical_kept ? std::sqrt(wx * wx + wy * wy) : std::sqrt(wx * wx + wy * wy + wz * wz);
  reach.vertical_m = vertical_kept ? wz : reach.horizontal_m;
  // R q - R_c q = R_nom Rz(yaw) (Q - Q_c) q + (A - I) R_c q, A the yaw change's turn about the
  // vertical: roll and pitch within a ball, yaw along an arc about the LiDAR.
  reach.directional = vertical_kept;
  const double yaw = std::min(deg_to_rad(std::abs(half_width[2])), kPi);
  reach.yaw_chord = chord(yaw), reach.yaw_sin_half = std::sin(0.5 * yaw);
  reach.tilt_chord = chord(tilt);
  reach.wx_m = std::abs(wx), reach.wy_m = std::abs(wy);
  return reach;
}

void PhiUpperBound::frame_poses(const Xi& centre, const MountRotation& mount, FramePoses& poses) const {
  const Eigen::Isometry3d T_centre = T_from_xi(centre, mount);
  const auto& frames = cost_.frames();
  poses.R.resize(frames.size());
  poses.t.resize(frames.size());
  poses.turn.resize(frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const Eigen::Isometry3d T = cost_.frame_transform(f, T_centre, cost_.options().lidar_time_offset_s);
    poses.R[f] = T.linear();
    poses.t[f] = T.translation();
    const Eigen::Matrix3d motion = T.linear() * T_centre.linear().transpose();  // a turn about the vertical
    poses.turn[f] = Eigen::Vector2d(motion(0, 0), motion(1, 0));
  }
}

double PhiUpperBound::over_box(const Xi& centre, const Xi& half_width, const MountRotation& mount) const {
  const Reach reach = reach_of(half_width, mount);
  FramePoses poses;
  frame_poses(centre, mount, poses);
  const int threads = cost_.options().num_threads > 0 ? cost_.options().num_threads : omp_get_max_threads();
  std::vector<double> partial(blocks_.size(), 0.0);
#pragma omp parallel for schedule(guided) num_threads(threads)
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(blocks_.size()); ++b) {
    const std::size_t f = blocks_[b].frame;
    partial[b] = block_bound(blocks_[b], poses.R[f], poses.t[f], poses.turn[f], reach, nullptr);
  }
  double total = 0.0;
  for (double value : partial) total += value;
  return total;
}

std::size_t PhiUpperBound::restrict_to(const Xi& centre, const Xi& half_width, const MountRotation& mount) {
  const Reach reach = reach_of(half_width, mount);
  FramePoses poses;
  frame_poses(centre, mount, poses);
  std::vector<std::vector<std::uint32_t>> reaching(blocks_.size());
  const int threads = cost_.options().num_threads > 0 ? cost_.options().num_threads : omp_get_max_threads();
#pragma omp parallel for schedule(guided) num_threads(threads)
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(blocks_.size()); ++b) {
    const std::size_t f = blocks_[b].frame;
    block_bound(blocks_[b], poses.R[f], poses.t[f], poses.turn[f], reach, &reaching[b]);
  }
  for (auto& active : active_) active.clear();
  std::size_t kept = 0;
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    auto& active = active_[blocks_[b].frame];
    active.insert(active.end(), reaching[b].begin(), reaching[b].end());
    kept += reaching[b].size();
  }
  make_blocks();
  return kept;
}

CostFunction PhiUpperBound::cost_of_kept_points() const {
  std::vector<PreparedFrame> frames;
  for (std::size_t f = 0; f < active_.size(); ++f)
    if (!active_[f].empty()) frames.push_back(frame_with_points(cost_.frames()[f], active_[f]));
  return CostFunction(std::move(frames), cost_.options());
}

double PhiUpperBound::mean_active_range_m() const {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t f = 0; f < active_.size(); ++f)
    for (std::uint32_t i : active_[f]) sum += norm_m_[f][i], ++n;
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

}  // namespace liraco
