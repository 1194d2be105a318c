#include "liraco/cost/phi_bound.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "liraco/geometry/rotation.hpp"
#include "liraco/occupancy/polar_point.hpp"

namespace liraco {
namespace {

constexpr std::size_t kBoundBlockPoints = 4096;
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
// it can reach.
struct PointReach {
  double rho, z_min;
};

double asin_upper(double ratio) {  // asin(x) <= x / sqrt(1 - x^2)
  return ratio >= 0.5 ? (ratio >= 1.0 ? kPi : std::asin(ratio)) : ratio / std::sqrt(1.0 - ratio * ratio);
}

// The restrainer's bound times the cell weight's for the rows given, at horizontal range r; 0
// when no reachable point lies in the band and the range limits.
template <typename Weight>
double score_upper(const OccupancyGrid& grid, Restrainer restrainer, double r, const PointReach& reach,
                   const Weight& weight_of_bins) {
  const double tan_half = grid.tan_half_vertical;
  const double r_high = r + reach.rho, r_low = std::max(r - reach.rho, 0.0);
  if (reach.z_min > r_high * tan_half) return 0.0;
  const int bin_first = std::max(bin_at(grid, r_low), grid.min_bin);
  const int bin_last = std::min(bin_at(grid, r_high), grid.max_bin);
  if (bin_first > bin_last) return 0.0;
  const float weight = weight_of_bins(bin_first, bin_last);
  if (weight == 0.0f) return 0.0;
  return weight * restrainer_upper(restrainer, reach.z_min, std::max(r_low, grid.min_range_edge_m()) * tan_half,
                                   r_high * tan_half);
}

// Row k's centre offset from the point's azimuth in row k's own frame, wrapped into [-pi, pi).
double row_offset_rad(const OccupancyGrid& grid, const RowPose& pose, int row, double x, double y) {
  const RowPose::Planar q = pose.into_row(x, y);
  double offset = fast_atan2(q.y, q.x) - grid.row_centre_rad[row];
  offset -= 2.0 * kPi * std::floor((offset + kPi) / (2.0 * kPi));
  return offset;
}

PosedRows posed_rows_of(const PosedFrustaIndex& posed) {
  PosedRows rows;
  rows.poses = &posed.row_poses();
  rows.group.reserve(rows.poses->size());
  const auto& poses = *rows.poses;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    rows.max_shift_m = std::max(rows.max_shift_m, std::hypot(poses[k].tx_m, poses[k].ty_m));
    rows.max_turn_rad = std::max(rows.max_turn_rad, std::abs(std::atan2(poses[k].sin_theta, poses[k].cos_theta)));
    const bool same = k > 0 && poses[k].cos_theta == poses[k - 1].cos_theta && poses[k].sin_theta == poses[k - 1].sin_theta &&
                      poses[k].tx_m == poses[k - 1].tx_m && poses[k].ty_m == poses[k - 1].ty_m;
    rows.group.push_back(k == 0 ? 0 : rows.group.back() + (same ? 0 : 1));
    if (k == 0) continue;
    const double turn = std::atan2(poses[k].sin_theta * poses[k - 1].cos_theta - poses[k].cos_theta * poses[k - 1].sin_theta,
                                   poses[k].cos_theta * poses[k - 1].cos_theta + poses[k].sin_theta * poses[k - 1].sin_theta);
    rows.max_step_rad = std::max(rows.max_step_rad, std::abs(turn));
    rows.max_step_m = std::max(rows.max_step_m, std::hypot(poses[k].tx_m - poses[k - 1].tx_m, poses[k].ty_m - poses[k - 1].ty_m));
  }
  return rows;
}

// Rows in time order turn the point's row-frame azimuth by at most `drift` each (the largest turn
// plus the largest step over the range, well under the row spacing on real drives), so its offset
// g(k) to row k's centre falls by spacing -+ drift a row: the rows that can hold it (|g| within
// half a beam plus the reach's angle) are one run, found by fixed-point steps from the sweep-frame
// row and scanned outwards until g leaves the window; near the seam the other end of the sweep is
// searched too. Each is then tested in its own frame, as the posed index scores it.
double posed_score_upper(const OccupancyGrid& grid, const WeightPyramid& pyramid, const PosedRows& posed,
                         Restrainer restrainer, double x, double y, const PointReach& reach) {
  const auto& poses = *posed.poses;
  const int rows = grid.num_rows;
  const double spacing = grid.azimuth_spacing_rad;
  const double r_ref = std::sqrt(x * x + y * y);
  const double r_min = r_ref - posed.max_shift_m - reach.rho;
  const double drift = posed.max_step_rad + (r_min > 0.0 ? posed.max_step_m / r_min : kPi);
  const double delta_max = r_min > 0.0 ? asin_upper(reach.rho / r_min) : kPi;
  const double window = grid.half_horizontal_rad + delta_max + 1e-9;
  const double azimuth = fast_atan2(y, x);
  const double displacement = posed.max_turn_rad + (r_min > 0.0 ? asin_upper(posed.max_shift_m / r_min) : kPi);
  const auto offset = [&](int row) { return row_offset_rad(grid, poses[row], row, x, y); };
  // Row `row` tested with the point already in its frame (its range and azimuth there).
  const auto score_at = [&](int row, double r, double azimuth_in_row) {
    const double delta = r > 0.0 ? asin_upper(reach.rho / r) : kPi;
    double off = azimuth_in_row - grid.row_centre_rad[row];
    off -= 2.0 * kPi * std::floor((off + kPi) / (2.0 * kPi));
    if (std::abs(off) > grid.half_horizontal_rad + delta + 1e-9) return 0.0;
    return score_upper(grid, restrainer, r, reach,
                       [&](int b0, int b1) { return largest_weight(grid, pyramid, row, row, b0, b1); });
  };
  const auto score_in_row = [&](int row) {
    const RowPose::Planar q = poses[row].into_row(x, y);
    return score_at(row, std::sqrt(q.x * q.x + q.y * q.y), fast_atan2(q.y, q.x));
  };
  // Where the run search does not apply: every row within the displacement, each in its frame --
  // once per pose group (the Navtech stamps rows in packets that share a time, hence a pose).
  const auto exhaustive = [&] {
    double best = 0.0;
    int group = -1;
    double r = 0.0, azimuth_in_row = 0.0;
    const auto visit = [&](int row) {
      if (posed.group[row] != group) {
        group = posed.group[row];
        const RowPose::Planar q = poses[row].into_row(x, y);
        r = std::sqrt(q.x * q.x + q.y * q.y);
        azimuth_in_row = fast_atan2(q.y, q.x);
      }
      best = std::max(best, score_at(row, r, azimuth_in_row));
    };
    const double span = window + displacement + 2.0 * spacing;
    if (!grid.regular_azimuths || span >= kPi) {
      for (int row = 0; row < rows; ++row) visit(row);
      return best;
    }
    const RowSpan span_rows = rows_within(grid, azimuth, span);
    for (int s = 0; s < span_rows.count; ++s)
      for (int row = span_rows.first[s]; row <= span_rows.last[s]; ++row) visit(row);
    return best;
  };
  if (!grid.regular_azimuths || drift > 0.9 * spacing || window > 0.25 * kPi) return exhaustive();
  const int longest = static_cast<int>(std::ceil(2.0 * window / (spacing - drift))) + 4;
  bool converged = true;
  double best = 0.0;
  // The run around the crossing nearest `start`: [first, last] the rows scanned.
  const auto scan_from = [&](int start, int& first, int& last) {
    int row = start;
    double g = offset(row);
    for (int step = 0; step < 8; ++step) {
      const int next = std::clamp(row + static_cast<int>(std::lround(g / spacing)), 0, rows - 1);
      if (next == row) break;
      row = next, g = offset(row);
    }
    if (std::abs(g) > 0.5 * (spacing + drift) + 1e-9 && row != 0 && row != rows - 1) converged = false;
    first = last = row;
    for (int k = row; k < rows; ++k) {  // g falls with k
      const double gk = k == row ? g : offset(k);
      if (gk < -window) break;
      last = k;
      if (gk <= window) best = std::max(best, score_in_row(k));
      if (k - row >= longest) converged = false;
    }
    for (int k = row - 1; k >= 0; --k) {
      const double gk = offset(k);
      if (gk > window) break;
      first = k;
      if (gk >= -window) best = std::max(best, score_in_row(k));
      if (row - k >= longest) converged = false;
    }
  };
  const int start = std::min(static_cast<int>(azimuth_past_rad(azimuth, grid.first_row_lower_rad) / spacing), rows - 1);
  int first = 0, last = 0;
  scan_from(start, first, last);
  const int seam = static_cast<int>(std::ceil((window + displacement + spacing) / (spacing - drift))) + 3;
  if (first < seam || last > rows - 1 - seam) {
    int first2 = 0, last2 = 0;
    scan_from(first < seam ? rows - 1 : 0, first2, last2);
  }
  if (!converged) return exhaustive();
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
    if (frame.posed) posed_rows_[f] = posed_rows_of(*frame.posed);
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
                                  const Reach& reach, std::vector<std::uint32_t>* reaching) const {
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
    Eigen::Vector3d p = R * Eigen::Vector3d(frame.x_m[i], frame.y_m[i], frame.z_m[i]) + t;
    if (posed) {  // the deskew is a planar rigid motion: the ball stays a ball, heights stay
      const PlanarStep d = frame.deskew_step(i);
      p = Eigen::Vector3d(d.c * p.x() - d.s * p.y() + d.tx_m, d.s * p.x() + d.c * p.y() + d.ty_m, p.z());
    }
    const double norm = (1.0 + 1e-6) * norms[i];  // |p| was rounded to float
    PointReach point;
    point.rho = reach.chord_horizontal * norm + reach.horizontal_m + kSlackM;
    point.z_min = std::max(std::abs(p.z()) - (reach.chord_vertical * norm + reach.vertical_m + kSlackM), 0.0);
    double score = 0.0;
    if (posed) {
      score = posed_score_upper(grid, pyramid, posed_rows_[block.frame], restrainer, p.x(), p.y(), point);
    } else {
      const double r = std::sqrt(p.x() * p.x() + p.y() * p.y());
      const RowSpan rows = rows_within(grid, fast_atan2(p.y(), p.x()), r > 0.0 ? asin_upper(point.rho / r) : kPi);
      score = score_upper(grid, restrainer, r, point, [&](int b0, int b1) {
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
  return reach;
}

void PhiUpperBound::frame_poses(const Xi& centre, const MountRotation& mount, std::vector<Eigen::Matrix3d>& R,
                                std::vector<Eigen::Vector3d>& t) const {
  const Eigen::Isometry3d T_centre = T_from_xi(centre, mount);
  const auto& frames = cost_.frames();
  R.resize(frames.size());
  t.resize(frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const Eigen::Isometry3d T = cost_.frame_transform(f, T_centre, cost_.options().lidar_time_offset_s);
    R[f] = T.linear();
    t[f] = T.translation();
  }
}

double PhiUpperBound::over_box(const Xi& centre, const Xi& half_width, const MountRotation& mount) const {
  const Reach reach = reach_of(half_width, mount);
  std::vector<Eigen::Matrix3d> R;
  std::vector<Eigen::Vector3d> t;
  frame_poses(centre, mount, R, t);
  const int threads = cost_.options().num_threads > 0 ? cost_.options().num_threads : omp_get_max_threads();
  std::vector<double> partial(blocks_.size(), 0.0);
#pragma omp parallel for schedule(guided) num_threads(threads)
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(blocks_.size()); ++b)
    partial[b] = block_bound(blocks_[b], R[blocks_[b].frame], t[blocks_[b].frame], reach, nullptr);
  double total = 0.0;
  for (double value : partial) total += value;
  return total;
}

std::size_t PhiUpperBound::restrict_to(const Xi& centre, const Xi& half_width, const MountRotation& mount) {
  const Reach reach = reach_of(half_width, mount);
  std::vector<Eigen::Matrix3d> R;
  std::vector<Eigen::Vector3d> t;
  frame_poses(centre, mount, R, t);
  std::vector<std::vector<std::uint32_t>> reaching(blocks_.size());
  const int threads = cost_.options().num_threads > 0 ? cost_.options().num_threads : omp_get_max_threads();
#pragma omp parallel for schedule(guided) num_threads(threads)
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(blocks_.size()); ++b)
    block_bound(blocks_[b], R[blocks_[b].frame], t[blocks_[b].frame], reach, &reaching[b]);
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

double PhiUpperBound::mean_active_range_m() const {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t f = 0; f < active_.size(); ++f)
    for (std::uint32_t i : active_[f]) sum += norm_m_[f][i], ++n;
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

}  // namespace liraco
