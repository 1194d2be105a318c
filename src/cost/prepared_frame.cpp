#include "liraco/cost/prepared_frame.hpp"

#include <cmath>
#include <stdexcept>

#include "liraco/util/input_error.hpp"
#include "liraco/lidar/beam_density.hpp"
#include "liraco/motion/planar_motion.hpp"
#include "liraco/util/parallel_for_each.hpp"

namespace liraco {

LidarScan preprocessed_scan(const LidarScan& source, const LidarPreprocessOptions& options, bool weigh_rings,
                            std::size_t& ground_removed) {
  LidarScan scan = source;
  if (weigh_rings) scan.point_weight = beam_density_weights(scan);
  std::vector<bool> keep(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double r = std::sqrt(double(scan.x_m[i]) * scan.x_m[i] + double(scan.y_m[i]) * scan.y_m[i] +
                               double(scan.z_m[i]) * scan.z_m[i]);
    keep[i] = std::isfinite(r) && r >= options.min_range_m && r <= options.max_range_m;
  }
  scan.keep_if(keep);
  ground_removed += remove_ground(scan, options.ground);
  return scan;
}
namespace {

// Each point's firing time, from which deskew_step gives the radar's motion from then to the
// scan's stamp (the series it uses holds for turns up to kMaxSeriesTurnRad).
void append_deskew(const LidarScan& scan, const EgoMotion& motion, PreparedFrame& out) {
  if (out.deskewed()) throw std::logic_error("deskew: one LiDAR scan a motion-compensated frame");
  out.deskew_twist = {motion.vx_mps, motion.vy_mps, motion.yaw_rate_radps};
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double turn_rad = std::abs(motion.yaw_rate_radps * double(scan.point_time_s[i]));
    if (!(turn_rad <= kMaxSeriesTurnRad))
      throw InputError(scan.source_path, "a point fired " + std::to_string(scan.point_time_s[i]) +
                                             " s from the scan's stamp, while the radar turns " +
                                             std::to_string(turn_rad * 180.0 / 3.14159265358979) +
                                             " deg: more than 91 deg within a scan is not a motion to deskew");
  }
  out.deskew_times = pack_firing_times(scan.point_time_s);
}

void append_cropped(const LidarScan& source, const LidarPreprocessOptions& options, const EgoMotion* deskew_motion,
                    PreparedFrame& out) {
  const LidarScan scan =
      preprocessed_scan(source, options, options.beam_density_weighting, out.ground_points_removed);
  if (deskew_motion) append_deskew(scan, *deskew_motion, out);
  out.x_m.insert(out.x_m.end(), scan.x_m.begin(), scan.x_m.end());
  out.y_m.insert(out.y_m.end(), scan.y_m.begin(), scan.y_m.end());
  out.z_m.insert(out.z_m.end(), scan.z_m.begin(), scan.z_m.end());
  if (options.beam_density_weighting) out.weight.insert(out.weight.end(), scan.point_weight.begin(), scan.point_weight.end());
}

// Row i posed in the radar frame at the reference time.
std::vector<RowPose> row_poses(const RadarSweep& sweep, const EgoMotion& motion, std::int64_t reference_time_us) {
  std::vector<RowPose> poses(static_cast<std::size_t>(sweep.num_rows));
  for (int row = 0; row < sweep.num_rows; ++row) {
    const double dt_s = static_cast<double>(sweep.row_time_us[row] - reference_time_us) * 1e-6;
    const Eigen::Isometry3d T = radar_pose_after(motion, dt_s);
    poses[row] = {T.linear()(0, 0), T.linear()(1, 0), T.translation().x(), T.translation().y()};
  }
  return poses;
}

void require_points(const PreparedFrame& prepared, const Frame& frame) {
  if (prepared.x_m.empty())
    throw InputError(frame.radar.source_path, "no LiDAR points left after cropping and ground removal");
}

}  // namespace

Eigen::Vector3d PreparedFrame::radar_point(std::size_t i, const Eigen::Isometry3d& T_radar_lidar) const {
  const Eigen::Vector3d p = T_radar_lidar * Eigen::Vector3d(x_m[i], y_m[i], z_m[i]);
  if (!deskewed()) return p;
  const PlanarStep d = deskew_step(i);
  return {d.c * p.x() - d.s * p.y() + d.tx_m, d.s * p.x() + d.c * p.y() + d.ty_m, p.z()};
}

PreparedFrame frame_with_points(const PreparedFrame& frame, const std::vector<std::uint32_t>& points) {
  PreparedFrame kept = frame;  // every field, then the per-point ones narrowed
  const auto narrowed = [&](const auto& values) {
    std::remove_cvref_t<decltype(values)> out;
    if (values.empty()) return out;
    out.reserve(points.size());
    for (std::uint32_t i : points) out.push_back(values[i]);
    return out;
  };
  kept.x_m = narrowed(frame.x_m), kept.y_m = narrowed(frame.y_m), kept.z_m = narrowed(frame.z_m);
  kept.weight = narrowed(frame.weight);
  kept.deskew_times.ticks = narrowed(frame.deskew_times.ticks);
  return kept;
}

std::vector<PreparedFrame> prepare_frame(const Frame& frame, const PrepareOptions& options, double dataset_min_range_m) {
  auto grid = std::make_shared<OccupancyGrid>(build_occupancy_grid(frame.radar, options.occupancy, dataset_min_range_m));
  if (!options.motion.compensate) {
    PreparedFrame prepared;
    prepared.index = make_containment_index(*grid, options.index);
    prepared.grid = std::move(grid);
    prepared.motion = frame.ego_motion;
    prepared.reference_time_us = frame.lidar_scans.empty() ? 0 : frame.lidar_scans.front().time_us;
    for (const LidarScan& scan : frame.lidar_scans)
      append_cropped(scan, options.lidar, nullptr, prepared);
    require_points(prepared, frame);
    return {std::move(prepared)};
  }
  if (!frame.ego_motion)
    throw InputError(frame.radar.source_path, "no ego-motion for this sweep (motion compensation needs it)");
  std::vector<PreparedFrame> per_scan;
  for (const LidarScan& scan : frame.lidar_scans) {
    PreparedFrame prepared;
    prepared.grid = grid;
    prepared.motion = frame.ego_motion;
    prepared.reference_time_us = scan.time_us;
    prepared.posed = std::make_shared<PosedFrustaIndex>(*grid, row_poses(frame.radar, *frame.ego_motion, scan.time_us));
    prepared.index = prepared.posed;
    if (scan.point_time_s.size() != scan.size())
      throw InputError(scan.source_path, "no per-point times, so the scan cannot be deskewed");
    append_cropped(scan, options.lidar, &*frame.ego_motion, prepared);
    require_points(prepared, frame);
    per_scan.push_back(std::move(prepared));
  }
  return per_scan;
}

namespace {

// Frames 0 .. n-1 as `frame_at` gives them, prepared on every core, in order.
template <typename FrameAt>
std::vector<PreparedFrame> prepare_each(std::size_t n, const PrepareOptions& options, double dataset_min_range_m,
                                        const FrameAt& frame_at) {
  options.occupancy.validate();
  std::vector<std::vector<PreparedFrame>> prepared(n);
  parallel_for_each(n, 0,
                    [&](std::size_t k) { prepared[k] = prepare_frame(frame_at(k), options, dataset_min_range_m); });
  std::vector<PreparedFrame> all;
  for (auto& group : prepared)
    for (auto& frame : group) all.push_back(std::move(frame));
  return all;
}

}  // namespace

std::vector<PreparedFrame> prepare_frames(const std::vector<Frame>& frames, const PrepareOptions& options,
                                          double dataset_min_range_m) {
  return prepare_each(frames.size(), options, dataset_min_range_m,
                      [&](std::size_t k) -> const Frame& { return frames[k]; });
}

std::vector<PreparedFrame> prepare_frames(const Dataset& dataset, const PrepareOptions& options) {
  if (!dataset.frames_deferred) return prepare_frames(dataset.frames, options, dataset.radar_min_range_m);
  return prepare_each(dataset.frames.size(), options, dataset.radar_min_range_m,
                      [&](std::size_t k) { return read_frame(dataset, k); });
}

}  // namespace liraco
