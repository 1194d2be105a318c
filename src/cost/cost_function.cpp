#include "liraco/cost/cost_function.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <type_traits>

#include "liraco/cost/direction_groups.hpp"
#include "liraco/motion/planar_motion.hpp"
#include "liraco/util/parallel_for_each.hpp"

namespace liraco {
namespace {

// A block of points is one parallel task and one batch; direction groups never straddle blocks.
constexpr std::size_t kBlockPoints = 1024;

// Band, bin, restrainer and fast row of up to kBlockPoints points near the band, over
// contiguous arrays so the compiler can vectorise it. Every operation is the one the scalar
// functions of polar_point.hpp and restrainer.hpp perform, in the same order (and no FMA
// contraction), so the results are bit-identical to theirs.
struct NearBandBatch {
  double x[kBlockPoints], y[kBlockPoints], z[kBlockPoints];
  double restrainer[kBlockPoints];
  float weight[kBlockPoints];      // the points' own weights (1 when the frame has none)
  std::int32_t bin[kBlockPoints];  // -1: outside the band or the range limits
  std::int32_t row[kBlockPoints];  // regular sweeps: -1 between rows; -2 near a row edge, decide exactly
};
static_assert(BandSample::kRowUnknown == -2, "the batch's near-edge row is the indexes' unknown row");

struct BatchConstants {
  double tan_half, tan2, offset_m, inverse_resolution, centre_fraction, min_bin, max_bin;
  double first_row_lower_rad, inverse_spacing, spacing_rad, beam_width_rad;
  double num_rows;
  Restrainer restrainer;
};

template <Restrainer kRestrainer>
__attribute__((always_inline)) inline void near_band_loop(NearBandBatch& b, std::size_t n,
                                                          const BatchConstants& c) {
  constexpr double kTwoPi = 2.0 * kPi, kSafeRad = 1e-8;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = b.x[k], y = b.y[k], z = b.z[k];
    const double r2 = x * x + y * y;
    const double r = std::sqrt(r2);
    const double bin = std::floor((r - c.offset_m) * c.inverse_resolution - c.centre_fraction + 0.5);
    const bool in_band = !(z * z > r2 * c.tan2) & !(bin < c.min_bin) & !(bin > c.max_bin);
    b.restrainer[k] = restrainer_value(kRestrainer, z, r * c.tan_half);
    b.bin[k] = in_band ? static_cast<std::int32_t>(bin) : -1;
    const double angle = fast_atan2(y, x);
    const bool zero_direction = std::abs(x) == 0.0 && std::abs(y) == 0.0;
    double past = angle - c.first_row_lower_rad;
    past = past < 0.0 ? past + kTwoPi : past;
    past = past < 0.0 ? past + kTwoPi : past;
    past = past >= kTwoPi ? past - kTwoPi : past;
    const double u = past * c.inverse_spacing;
    const double row_real = std::floor(u);
    const double within = past - row_real * c.spacing_rad;
    const bool near_edge = (within < kSafeRad) | (within > c.spacing_rad - kSafeRad) |
                           (std::abs(within - c.beam_width_rad) < kSafeRad) | (past > kTwoPi - kSafeRad) |
                           zero_direction;
    const double row_clamped = row_real >= c.num_rows ? 0.0 : row_real;
    const double past_lower = (u - row_clamped) * c.spacing_rad;
    const double row = near_edge ? -2.0 : past_lower < c.beam_width_rad ? row_clamped : -1.0;
    b.row[k] = static_cast<std::int32_t>(row);
  }
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void process_near_band(NearBandBatch& b,
                                                                                    std::size_t n,
                                                                                    const BatchConstants& c) {
  switch (c.restrainer) {
    case Restrainer::kParabolic:
      return near_band_loop<Restrainer::kParabolic>(b, n, c);
    case Restrainer::kPaper:
      return near_band_loop<Restrainer::kPaper>(b, n, c);
    case Restrainer::kBox:
      return near_band_loop<Restrainer::kBox>(b, n, c);
    case Restrainer::kAuthors:
      return near_band_loop<Restrainer::kAuthors>(b, n, c);
  }
}

BatchConstants batch_constants(const OccupancyGrid& grid, Restrainer restrainer) {
  return {grid.tan_half_vertical,
          grid.tan_half_vertical * grid.tan_half_vertical,
          grid.range.offset_m,
          grid.inverse_resolution,
          grid.range.bin_centre_fraction,
          static_cast<double>(grid.min_bin),
          static_cast<double>(grid.max_bin),
          grid.first_row_lower_rad,
          grid.inverse_azimuth_spacing,
          grid.azimuth_spacing_rad,
          2.0 * grid.half_horizontal_rad,
          static_cast<double>(grid.num_rows),
          restrainer};
}

// The points of a block's groups that may reach the band, transformed exactly (double, the
// same expression the scalar path evaluates), as a batch.
struct ExactTransform {
  double r[9];
  double t[3];
};

ExactTransform exact_transform(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  ExactTransform T{};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) T.r[3 * row + col] = R(row, col);
    T.t[row] = t[row];
  }
  return T;
}

// The per-point deskew motion of the compensated path (PreparedFrame::deskew_step).
struct DeskewArrays {
  const float* dt_s = nullptr;
  PlanarTwist twist;
};

// Runs of consecutive points of a block (offsets from its first point) near the band.
struct PointRuns {
  std::uint32_t begin[kBlockPoints], end[kBlockPoints];
  std::size_t count = 0;
};

// The runs' points into the batch, transformed exactly and, for motion-compensated frames, then
// moved by their own planar deskew (a branch-free series in their firing time): contiguous loads,
// so the loops vectorise without gathers.
template <bool kDeskewed>
__attribute__((always_inline)) inline std::size_t runs_into_batch(
    const float* x, const float* y, const float* z, const float* weight, const DeskewArrays& d,
    const PointRuns& runs, const ExactTransform& T, NearBandBatch& batch) {
  std::size_t slot = 0;
  for (std::size_t r = 0; r < runs.count; ++r) {
    const std::size_t first = runs.begin[r], n = runs.end[r] - first;
    const float *xr = x + first, *yr = y + first, *zr = z + first;
    double *bx = batch.x + slot, *by = batch.y + slot, *bz = batch.z + slot;
    for (std::size_t k = 0; k < n; ++k) {
      const double px = xr[k], py = yr[k], pz = zr[k];
      const double rx = T.r[0] * px + T.r[1] * py + T.r[2] * pz + T.t[0];
      const double ry = T.r[3] * px + T.r[4] * py + T.r[5] * pz + T.t[1];
      bz[k] = T.r[6] * px + T.r[7] * py + T.r[8] * pz + T.t[2];
      if constexpr (kDeskewed) {
        const PlanarStep step = planar_step(d.twist, d.dt_s[first + k]);
        bx[k] = step.c * rx - step.s * ry + step.tx_m;
        by[k] = step.s * rx + step.c * ry + step.ty_m;
      } else {
        bx[k] = rx;
        by[k] = ry;
      }
    }
    for (std::size_t k = 0; k < n; ++k) batch.weight[slot + k] = weight ? weight[first + k] : 1.0f;
    slot += n;
  }
  return slot;
}

__attribute__((target_clones("avx512f", "avx2", "default"))) std::size_t transform_into_batch(
    const float* x, const float* y, const float* z, const float* weight, const PointRuns& runs,
    const ExactTransform& T, NearBandBatch& batch) {
  return runs_into_batch<false>(x, y, z, weight, DeskewArrays{}, runs, T, batch);
}

__attribute__((target_clones("avx512f", "avx2", "default"))) std::size_t transform_deskewed_into_batch(
    const float* x, const float* y, const float* z, const float* weight, DeskewArrays d,
    const PointRuns& runs, const ExactTransform& T, NearBandBatch& batch) {
  return runs_into_batch<true>(x, y, z, weight, d, runs, T, batch);
}

// The block's groups that may reach the band, as runs (neighbouring kept groups merged).
void runs_near_band(const DirectionGroups& groups, std::size_t block_start, const BandReach& reach,
                    PointRuns& runs) {
  runs.count = 0;
  const std::size_t block = block_start / kBlockPoints;
  if (!may_reach_band(groups.block, block, reach)) return;
  for (std::size_t g = groups.block_first_group[block]; g < groups.block_first_group[block + 1]; ++g) {
    if (!may_reach_band(groups.group, g, reach)) continue;
    const auto first = static_cast<std::uint32_t>(groups.first_point[g] - block_start);
    const auto end = static_cast<std::uint32_t>(groups.first_point[g + 1] - block_start);
    if (runs.count > 0 && runs.end[runs.count - 1] == first) {
      runs.end[runs.count - 1] = end;
    } else {
      runs.begin[runs.count] = first, runs.end[runs.count] = end;
      ++runs.count;
    }
  }
}

std::size_t gather_near_band(const PreparedFrame& frame, const DirectionGroups& groups,
                             std::size_t block_start, const BandReach& reach, const ExactTransform& T,
                             NearBandBatch& batch) {
  PointRuns runs;
  runs_near_band(groups, block_start, reach, runs);
  const float *x = &frame.x_m[block_start], *y = &frame.y_m[block_start], *z = &frame.z_m[block_start];
  const float* weight = frame.weight.empty() ? nullptr : &frame.weight[block_start];
  if (!frame.posed) return transform_into_batch(x, y, z, weight, runs, T, batch);
  const DeskewArrays d{&frame.deskew_dt_s[block_start], frame.deskew_twist};
  return transform_deskewed_into_batch(x, y, z, weight, d, runs, T, batch);
}

// The loop every path shares, block by block: the groups near the band (for motion-compensated
// frames, each point deskewed after the extrinsic, the band widened by the largest row shift),
// their points' band, bin and restrainer; then `visit(batch, points)`.
template <typename Visit>
void for_each_batch(const PreparedFrame& frame, const DirectionGroups& groups, std::size_t begin,
                    std::size_t end, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                    Restrainer restrainer, const Visit& visit) {
  const OccupancyGrid& grid = *frame.grid;
  const double shift_m = frame.posed ? frame.posed->max_shift_m() + 0.01 : 0.0;
  const BandReach reach = band_reach(R, t, grid.tan_half_vertical, shift_m);
  const BatchConstants constants = batch_constants(grid, restrainer);
  const ExactTransform exact = exact_transform(R, t);
  NearBandBatch batch;
  for (std::size_t block = begin; block < end; block += kBlockPoints) {
    const std::size_t points = gather_near_band(frame, groups, block, reach, exact, batch);
    process_near_band(batch, points, constants);
    visit(batch, points);
  }
}

// Where the accumulations report each point's cell: nowhere for phi and the normalised cost
// (compiled away); CoverageSink for the coverage objective.
struct NoCells {
  void contained(const NearBandBatch&, std::size_t, double) {}
  void contained_in(int, int, double) {}
  void empty(const NearBandBatch&, std::size_t, double) {}
};

// Frusta as recorded: the index answers the in-band points of each batch at once.
template <typename Cells>
CostValue accumulate(const PreparedFrame& frame, const DirectionGroups& groups, std::size_t begin,
                     std::size_t end, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                     Restrainer restrainer, Cells& cells) {
  const ContainmentIndex& index = *frame.index;
  CostValue sum;
  float weight[kBlockPoints];
  for_each_batch(frame, groups, begin, end, R, t, restrainer,
                 [&](const NearBandBatch& batch, std::size_t points) {
                   index.locate_weights(batch.x, batch.y, batch.z, batch.bin, batch.row, points, weight);
                   if constexpr (std::is_same_v<Cells, NoCells>) {
                     // Branch-free: a point outside the band or the frusta adds exactly 0.0 (h is finite).
                     for (std::size_t k = 0; k < points; ++k) {
                       const bool in_band = batch.bin[k] >= 0;
                       const double h = in_band ? batch.restrainer[k] * batch.weight[k] : 0.0;
                       sum.band_weight += h;
                       sum.band_points += in_band;
                       sum.phi += h * weight[k];
                       sum.contained_points += weight[k] != 0.0f;
                     }
                     return;
                   }
                   for (std::size_t k = 0; k < points; ++k) {
                     if (batch.bin[k] < 0) continue;
                     const double h = batch.restrainer[k] * batch.weight[k];
                     sum.band_weight += h;
                     ++sum.band_points;
                     if (weight[k] == 0.0f) {
                       cells.empty(batch, k, h);
                       continue;
                     }
                     sum.phi += h * weight[k];
                     ++sum.contained_points;
                     cells.contained(batch, k, h);
                   }
                 });
  return sum;
}

// Motion-compensated: the band weight (the normalised cost's denominator) is counted in the
// reference frame; containment and the restrainer come from the posed frustum's own frame.
template <typename Cells>
CostValue accumulate_posed(const PreparedFrame& frame, const DirectionGroups& groups, std::size_t begin,
                           std::size_t end, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                           Restrainer restrainer, Cells& cells) {
  const PosedFrustaIndex& posed = *frame.posed;
  CostValue sum;
  std::vector<PosedContainment> containing;
  for_each_batch(frame, groups, begin, end, R, t, restrainer,
                 [&](const NearBandBatch& batch, std::size_t points) {
                   containing.resize(points);
                   posed.locate_all(batch.x, batch.y, batch.z, points, containing.data());
                   for (std::size_t k = 0; k < points; ++k) {
                     const bool in_band = batch.bin[k] >= 0;
                     const double h = in_band ? batch.restrainer[k] * batch.weight[k] : 0.0;
                     if (in_band) {
                       sum.band_weight += h;
                       ++sum.band_points;
                     }
                     const PosedContainment& found = containing[k];
                     if (found.value == 0.0) {
                       if (in_band) cells.empty(batch, k, h);
                       continue;
                     }
                     sum.phi += found.value * batch.weight[k];
                     ++sum.contained_points;
                     cells.contained_in(found.row, found.bin, found.value / found.weight * batch.weight[k]);
                   }
                 });
  return sum;
}

// The coverage objective's cells of one frame: cell (row, bin) is row * bins + bin. In-band
// points no occupied frustum holds, where the frame cannot name their cell exactly (posed
// frusta, irregular rows), go to a bucket of the same shape after those, numbered by their
// nominal row in the reference frame; buckets are never occupied.
class CoverageSink {
 public:
  CoverageSink(const PreparedFrame& frame, CellCoverage& coverage)
      : frame_(frame),
        grid_(*frame.grid),
        bins_(static_cast<std::size_t>(grid_.num_bins)),
        cells_(static_cast<std::size_t>(grid_.num_rows) * bins_),
        rows_exact_(!frame.posed && polar_index_applies(grid_)),
        coverage_(coverage) {
    coverage_.reset(2 * cells_);
  }
  // A contained point of frusta as recorded: its cell is its row's on a regular sweep, else the
  // index's answer.
  void contained(const NearBandBatch& batch, std::size_t k, double h) {
    if (rows_exact_) {
      coverage_.add(cell(nominal_row(batch, k), batch.bin[k]), h);
      return;
    }
    BandSample sample;
    sample.in_band = true;
    sample.bin = batch.bin[k];
    const Containment found = frame_.index->locate(batch.x[k], batch.y[k], batch.z[k], sample);
    coverage_.add(cell(found.row, found.bin), h);
  }
  void contained_in(int row, int bin, double h) { coverage_.add(cell(row, bin), h); }
  void empty(const NearBandBatch& batch, std::size_t k, double h) {
    const int row = nominal_row(batch, k);
    if (row < 0) return;  // between rows
    coverage_.add(rows_exact_ ? cell(row, batch.bin[k]) : cells_ + cell(row, batch.bin[k]), h);
  }
  CoverageSums take(double saturation_weight) {
    return coverage_.take(saturation_weight, [&](std::uint32_t id) -> double {
      if (id >= cells_) return 0.0;
      return grid_.weight_at(static_cast<int>(id / bins_), static_cast<int>(id % bins_));
    });
  }

 private:
  std::size_t cell(int row, int bin) const {
    return static_cast<std::size_t>(row) * bins_ + static_cast<std::size_t>(bin);
  }
  int nominal_row(const NearBandBatch& batch, std::size_t k) const {
    return batch.row[k] == BandSample::kRowUnknown ? regular_row_of(grid_, batch.x[k], batch.y[k])
                                                   : batch.row[k];
  }

  const PreparedFrame& frame_;
  const OccupancyGrid& grid_;
  std::size_t bins_, cells_;
  bool rows_exact_;
  CellCoverage& coverage_;
};

// One whole frame on one thread (a cell's sum must be complete before it saturates).
CostValue accumulate_coverage(const PreparedFrame& frame, const DirectionGroups& groups,
                              const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const CostOptions& options,
                              CellCoverage& coverage) {
  CoverageSink cells(frame, coverage);
  CostValue sum = frame.posed
                      ? accumulate_posed(frame, groups, 0, frame.size(), R, t, options.restrainer, cells)
                      : accumulate(frame, groups, 0, frame.size(), R, t, options.restrainer, cells);
  sum.coverage_sums = cells.take(options.coverage.saturation_weight);
  return sum;
}

}  // namespace

void CostValue::add(const CostValue& other) {
  phi += other.phi;
  band_weight += other.band_weight;
  contained_points += other.contained_points;
  band_points += other.band_points;
  coverage_sums.occupied += other.coverage_sums.occupied;
  coverage_sums.empty += other.coverage_sums.empty;
}

double CostValue::objective(const CostOptions& options) const {
  switch (options.objective) {
    case Objective::kPhi:
      return phi;
    case Objective::kNormalised:
      return normalised();
    case Objective::kCoverage:
      return coverage(options.coverage);
  }
  return phi;
}

CostFunction::CostFunction(std::vector<PreparedFrame> frames, CostOptions options)
    : frames_(std::move(frames)), options_(options) {
  if (options_.num_threads < 0 || options_.num_threads > kMaxThreads)
    throw std::invalid_argument("the thread count must be 0 (all cores) to " + std::to_string(kMaxThreads));
  for (const PreparedFrame& frame : frames_)
    if (frame.posed && frame.posed->restrainer() != options_.restrainer)
      throw std::invalid_argument("posed frusta were prepared for another restrainer");
  groups_.resize(frames_.size());
  parallel_for_each(frames_.size(), options_.num_threads, [&](std::size_t f) {
    sort_points_by_direction(frames_[f]);
    groups_[f] = build_direction_groups(frames_[f], kBlockPoints);
  });
  for (std::size_t f = 0; f < frames_.size(); ++f)
    for (std::size_t begin = 0; begin < frames_[f].size(); begin += kBlockPoints)
      blocks_.push_back({f, begin, std::min(frames_[f].size(), begin + kBlockPoints)});
}

std::size_t CostFunction::point_count() const {
  std::size_t n = 0;
  for (const auto& frame : frames_) n += frame.size();
  return n;
}

std::size_t CostFunction::point_bytes() const {
  std::size_t bytes = 0;
  for (std::size_t f = 0; f < frames_.size(); ++f) {
    const PreparedFrame& frame = frames_[f];
    bytes += sizeof(float) * (frame.x_m.size() + frame.y_m.size() + frame.z_m.size() + frame.weight.size() +
                              frame.deskew_dt_s.size());
    bytes += groups_[f].bytes();
  }
  return bytes;
}

CostValue CostFunction::evaluate_block(const Block& block, const Eigen::Matrix3d& R,
                                       const Eigen::Vector3d& t) const {
  const PreparedFrame& frame = frames_[block.frame];
  NoCells cells;
  const DirectionGroups& groups = groups_[block.frame];
  if (frame.posed)
    return accumulate_posed(frame, groups, block.begin, block.end, R, t, options_.restrainer, cells);
  return accumulate(frame, groups, block.begin, block.end, R, t, options_.restrainer, cells);
}

Eigen::Isometry3d CostFunction::frame_transform(std::size_t frame, const Eigen::Isometry3d& T_radar_lidar,
                                                double lidar_time_offset_s) const {
  const std::optional<EgoMotion>& motion = frames_[frame].motion;
  if (lidar_time_offset_s == 0.0 || !motion) return T_radar_lidar;
  return radar_pose_after(*motion, lidar_time_offset_s) * T_radar_lidar;
}

CostValue CostFunction::evaluate_at(const Eigen::Isometry3d& T_radar_lidar,
                                    double lidar_time_offset_s) const {
  return evaluate_with(T_radar_lidar, lidar_time_offset_s, options_.objective);
}

double CostFunction::objective_as(const Eigen::Isometry3d& T_radar_lidar, Objective objective) const {
  CostOptions options = options_;
  options.objective = objective;
  return evaluate_with(T_radar_lidar, options_.lidar_time_offset_s, objective).objective(options);
}

CostValue CostFunction::evaluate_with(const Eigen::Isometry3d& T_radar_lidar, double lidar_time_offset_s,
                                      Objective objective) const {
  CostValue total;
  for (const CostValue& value : evaluate_parts(T_radar_lidar, lidar_time_offset_s, objective)) total.add(value);
  return total;
}

// Per block (per frame for coverage), in order: the total is their sum in this order.
std::vector<CostValue> CostFunction::evaluate_parts(const Eigen::Isometry3d& T_radar_lidar, double lidar_time_offset_s,
                                                    Objective objective) const {
  std::vector<Eigen::Matrix3d> R(frames_.size());
  std::vector<Eigen::Vector3d> t(frames_.size());
  for (std::size_t f = 0; f < frames_.size(); ++f) {
    const Eigen::Isometry3d T = frame_transform(f, T_radar_lidar, lidar_time_offset_s);
    R[f] = T.linear();
    t[f] = T.translation();
  }
  const int threads = options_.num_threads > 0 ? options_.num_threads : omp_get_max_threads();
  if (objective == Objective::kCoverage) return evaluate_coverage(R, t, threads);
  std::vector<CostValue> partial(blocks_.size());
#pragma omp parallel for schedule(guided) num_threads(threads)
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(blocks_.size()); ++b)
    partial[b] = evaluate_block(blocks_[b], R[blocks_[b].frame], t[blocks_[b].frame]);
  return partial;
}

std::vector<CostValue> CostFunction::evaluate_frames(const Eigen::Isometry3d& T_radar_lidar) const {
  std::vector<CostValue> parts = evaluate_parts(T_radar_lidar, options_.lidar_time_offset_s, options_.objective);
  if (options_.objective == Objective::kCoverage) return parts;
  std::vector<CostValue> per_frame(frames_.size());
  for (std::size_t b = 0; b < blocks_.size(); ++b) per_frame[blocks_[b].frame].add(parts[b]);
  return per_frame;
}

std::vector<CostValue> CostFunction::evaluate_sectors(const Eigen::Isometry3d& T_radar_lidar, int& sectors) const {
  if (options_.objective == Objective::kCoverage || sectors <= 1) {
    sectors = 1;
    return evaluate_frames(T_radar_lidar);
  }
  const std::vector<CostValue> parts = evaluate_parts(T_radar_lidar, options_.lidar_time_offset_s, options_.objective);
  std::vector<std::size_t> first_block(frames_.size() + 1, blocks_.size());
  for (std::size_t b = blocks_.size(); b-- > 0;) first_block[blocks_[b].frame] = b;
  for (std::size_t f = frames_.size(); f-- > 0;) first_block[f] = std::min(first_block[f], first_block[f + 1]);
  std::vector<CostValue> values(frames_.size() * static_cast<std::size_t>(sectors));
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const std::size_t f = blocks_[b].frame;
    const std::size_t count = first_block[f + 1] - first_block[f];
    const std::size_t sector = (b - first_block[f]) * static_cast<std::size_t>(sectors) / std::max<std::size_t>(count, 1);
    values[f * static_cast<std::size_t>(sectors) + sector].add(parts[b]);
  }
  return values;
}

std::vector<std::size_t> CostFunction::sweep_of_frame() const {
  std::vector<std::size_t> sweep(frames_.size());
  std::vector<const OccupancyGrid*> seen;
  for (std::size_t f = 0; f < frames_.size(); ++f) {
    const auto found = std::find(seen.begin(), seen.end(), frames_[f].grid.get());
    sweep[f] = static_cast<std::size_t>(found - seen.begin());
    if (found == seen.end()) seen.push_back(frames_[f].grid.get());
  }
  return sweep;
}

std::vector<double> frame_shares(const std::vector<CostValue>& per_frame, const CostValue& total, const CostOptions& options) {
  std::vector<double> shares;
  shares.reserve(per_frame.size());
  const double F = total.normalised(), D = total.band_weight;
  for (const CostValue& value : per_frame)
    shares.push_back(options.objective != Objective::kNormalised ? value.objective(options)
                     : D > 0.0                                   ? (value.phi - F * value.band_weight) / D
                                                                 : 0.0);
  return shares;
}

// Coverage needs each frame's cells whole: one frame per task.
std::vector<CostValue> CostFunction::evaluate_coverage(const std::vector<Eigen::Matrix3d>& R,
                                                       const std::vector<Eigen::Vector3d>& t, int threads) const {
  std::vector<CostValue> per_frame(frames_.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t f = 0; f < static_cast<std::int64_t>(frames_.size()); ++f) {
    thread_local CellCoverage coverage;
    per_frame[f] = accumulate_coverage(frames_[f], groups_[f], R[f], t[f], options_, coverage);
  }
  return per_frame;
}

std::vector<Containment> locate_points(const PreparedFrame& frame, const Eigen::Isometry3d& T_radar_lidar) {
  std::vector<Containment> out(frame.size());
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const Eigen::Vector3d p = frame.radar_point(i, T_radar_lidar);
    if (frame.posed) {
      const PosedContainment found = frame.posed->locate(p.x(), p.y(), p.z());
      out[i] = {found.weight, found.row, found.bin};
      continue;
    }
    const BandSample sample = band_sample(*frame.grid, p.x(), p.y(), p.z());
    if (sample.in_band) out[i] = frame.index->locate(p.x(), p.y(), p.z(), sample);
  }
  return out;
}

}  // namespace liraco
