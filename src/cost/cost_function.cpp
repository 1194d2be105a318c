#include "liraco/cost/cost_function.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "accumulate.hpp"
#include "coverage_sink.hpp"
#include "liraco/cost/direction_groups.hpp"
#include "liraco/cost/occupancy_pyramid.hpp"
#include "liraco/util/parallel_for_each.hpp"

namespace liraco {

using kernel::kBlockPoints;

namespace {

CostOptions checked(const CostOptions& options) {
  if (options.num_threads < 0 || options.num_threads > kMaxThreads)
    throw std::invalid_argument("the thread count must be 0 (all cores) to " + std::to_string(kMaxThreads));
  return options;
}

}  // namespace

CostFunction::CostFunction(std::vector<PreparedFrame> frames, CostOptions options) : options_(checked(options)) {
  auto prepared = std::make_shared<Prepared>();
  prepared->frames = std::move(frames);
  std::vector<PreparedFrame>& all = prepared->frames;
  prepared->groups.resize(all.size());
  parallel_for_each(all.size(), options_.num_threads, [&](std::size_t f) {
    sort_points_by_direction(all[f]);
    prepared->groups[f] = build_direction_groups(all[f], kBlockPoints);
  });
  for (std::size_t f = 0; f < all.size(); ++f)
    for (std::size_t begin = 0; begin < all[f].size(); begin += kBlockPoints)
      prepared->blocks.push_back({f, begin, std::min(all[f].size(), begin + kBlockPoints)});
  prepared_ = std::move(prepared);
}

CostFunction CostFunction::with_lidar_time_offset_s(double offset_s) const {
  CostOptions options = options_;
  options.lidar_time_offset_s = offset_s;
  return with_options(options);
}

CostFunction CostFunction::with_options(const CostOptions& options) const {
  CostFunction other = *this;
  other.options_ = checked(options);
  return other;
}

std::unique_ptr<ExtrinsicObjective> CostFunction::coarsened(int cell_factor, int point_stride) const {
  return std::make_unique<CostFunction>(coarsen_frames(prepared_->frames, cell_factor, point_stride), options_);
}

std::size_t CostFunction::point_count() const {
  std::size_t n = 0;
  for (const auto& frame : prepared_->frames) n += frame.size();
  return n;
}

std::size_t CostFunction::point_bytes() const {
  std::size_t bytes = 0;
  for (std::size_t f = 0; f < prepared_->frames.size(); ++f) {
    const PreparedFrame& frame = prepared_->frames[f];
    bytes += sizeof(float) * (frame.x_m.size() + frame.y_m.size() + frame.z_m.size() + frame.weight.size()) +
             frame.deskew_times.bytes();
    bytes += prepared_->groups[f].bytes();
  }
  return bytes;
}

CostValue CostFunction::evaluate_block(const Block& block, const Eigen::Matrix3d& R,
                                       const Eigen::Vector3d& t) const {
  const PreparedFrame& frame = prepared_->frames[block.frame];
  kernel::NoCells cells;
  const DirectionGroups& groups = prepared_->groups[block.frame];
  if (frame.posed)
    return kernel::accumulate_posed(frame, groups, block.begin, block.end, R, t, options_.restrainer, cells);
  return kernel::accumulate(frame, groups, block.begin, block.end, R, t, options_.restrainer, cells);
}

Eigen::Isometry3d CostFunction::frame_transform(std::size_t frame, const Eigen::Isometry3d& T_radar_lidar,
                                                double lidar_time_offset_s) const {
  const std::optional<EgoMotion>& motion = prepared_->frames[frame].motion;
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
  std::vector<Eigen::Matrix3d> R(prepared_->frames.size());
  std::vector<Eigen::Vector3d> t(prepared_->frames.size());
  for (std::size_t f = 0; f < prepared_->frames.size(); ++f) {
    const Eigen::Isometry3d T = frame_transform(f, T_radar_lidar, lidar_time_offset_s);
    R[f] = T.linear();
    t[f] = T.translation();
  }
  const int threads = options_.num_threads > 0 ? options_.num_threads : omp_get_max_threads();
  if (objective == Objective::kCoverage) return evaluate_coverage(R, t, threads);
  std::vector<CostValue> partial(prepared_->blocks.size());
#pragma omp parallel for schedule(guided) num_threads(threads)
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(prepared_->blocks.size()); ++b)
    partial[b] = evaluate_block(prepared_->blocks[b], R[prepared_->blocks[b].frame], t[prepared_->blocks[b].frame]);
  return partial;
}

std::vector<CostValue> CostFunction::evaluate_frames(const Eigen::Isometry3d& T_radar_lidar) const {
  std::vector<CostValue> parts = evaluate_parts(T_radar_lidar, options_.lidar_time_offset_s, options_.objective);
  if (options_.objective == Objective::kCoverage) return parts;
  std::vector<CostValue> per_frame(prepared_->frames.size());
  for (std::size_t b = 0; b < prepared_->blocks.size(); ++b) per_frame[prepared_->blocks[b].frame].add(parts[b]);
  return per_frame;
}

std::vector<CostValue> CostFunction::evaluate_sectors(const Eigen::Isometry3d& T_radar_lidar, int& sectors) const {
  if (options_.objective == Objective::kCoverage || sectors <= 1) {
    sectors = 1;
    return evaluate_frames(T_radar_lidar);
  }
  const std::vector<CostValue> parts = evaluate_parts(T_radar_lidar, options_.lidar_time_offset_s, options_.objective);
  std::vector<std::size_t> first_block(prepared_->frames.size() + 1, prepared_->blocks.size());
  for (std::size_t b = prepared_->blocks.size(); b-- > 0;) first_block[prepared_->blocks[b].frame] = b;
  for (std::size_t f = prepared_->frames.size(); f-- > 0;) first_block[f] = std::min(first_block[f], first_block[f + 1]);
  std::vector<CostValue> values(prepared_->frames.size() * static_cast<std::size_t>(sectors));
  for (std::size_t b = 0; b < prepared_->blocks.size(); ++b) {
    const std::size_t f = prepared_->blocks[b].frame;
    const std::size_t count = first_block[f + 1] - first_block[f];
    const std::size_t sector = (b - first_block[f]) * static_cast<std::size_t>(sectors) / std::max<std::size_t>(count, 1);
    values[f * static_cast<std::size_t>(sectors) + sector].add(parts[b]);
  }
  return values;
}

std::vector<std::size_t> CostFunction::sweep_of_frame() const {
  std::vector<std::size_t> sweep(prepared_->frames.size());
  std::vector<const OccupancyGrid*> seen;
  for (std::size_t f = 0; f < prepared_->frames.size(); ++f) {
    const auto found = std::find(seen.begin(), seen.end(), prepared_->frames[f].grid.get());
    sweep[f] = static_cast<std::size_t>(found - seen.begin());
    if (found == seen.end()) seen.push_back(prepared_->frames[f].grid.get());
  }
  return sweep;
}

// Coverage needs each frame's cells whole: one frame per task.
std::vector<CostValue> CostFunction::evaluate_coverage(const std::vector<Eigen::Matrix3d>& R,
                                                       const std::vector<Eigen::Vector3d>& t, int threads) const {
  std::vector<CostValue> per_frame(prepared_->frames.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t f = 0; f < static_cast<std::int64_t>(prepared_->frames.size()); ++f) {
    thread_local CellCoverage coverage;
    per_frame[f] = kernel::accumulate_coverage(prepared_->frames[f], prepared_->groups[f], R[f], t[f], options_, coverage);
  }
  return per_frame;
}

std::vector<Containment> locate_points(const PreparedFrame& frame, const Eigen::Isometry3d& T_radar_lidar) {
  std::vector<Containment> out(frame.size());
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const Eigen::Vector3d p = frame.radar_point(i, T_radar_lidar);
    const BandSample sample = band_sample(*frame.grid, p.x(), p.y(), p.z());
    // Posed frusta test the band in each row's own frame, not in the reference frame's.
    if (sample.in_band || frame.posed) out[i] = frame.index->locate(p.x(), p.y(), p.z(), sample);
  }
  return out;
}

}  // namespace liraco
