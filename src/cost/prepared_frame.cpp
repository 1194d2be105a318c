#include "liraco/cost/prepared_frame.hpp"

#include <cmath>
#include <exception>

#include "liraco/io/input_error.hpp"
#include "liraco/lidar/beam_density.hpp"

namespace liraco {
namespace {

void append_cropped(const LidarScan& source, const LidarPreprocessOptions& options, PreparedFrame& out) {
  LidarScan scan = source;
  if (options.beam_density_weighting) scan.point_weight = beam_density_weights(scan);
  std::vector<bool> keep(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double r = std::sqrt(double(scan.x_m[i]) * scan.x_m[i] + double(scan.y_m[i]) * scan.y_m[i] +
                               double(scan.z_m[i]) * scan.z_m[i]);
    keep[i] = std::isfinite(r) && r >= options.min_range_m && r <= options.max_range_m;
  }
  scan.keep_if(keep);
  out.ground_points_removed += remove_ground(scan, options.ground);
  out.x_m.insert(out.x_m.end(), scan.x_m.begin(), scan.x_m.end());
  out.y_m.insert(out.y_m.end(), scan.y_m.begin(), scan.y_m.end());
  out.z_m.insert(out.z_m.end(), scan.z_m.begin(), scan.z_m.end());
  if (options.beam_density_weighting) out.weight.insert(out.weight.end(), scan.point_weight.begin(), scan.point_weight.end());
}

}  // namespace

PreparedFrame prepare_frame(const Frame& frame, const PrepareOptions& options, double dataset_min_range_m) {
  PreparedFrame prepared;
  auto grid = std::make_shared<OccupancyGrid>(build_occupancy_grid(frame.radar, options.occupancy, dataset_min_range_m));
  prepared.index = make_containment_index(*grid, options.index);
  prepared.grid = std::move(grid);
  for (const LidarScan& scan : frame.lidar_scans) append_cropped(scan, options.lidar, prepared);
  if (prepared.x_m.empty())
    throw InputError(frame.radar.source_path, "no LiDAR points left after cropping and ground removal");
  return prepared;
}

std::vector<PreparedFrame> prepare_frames(const std::vector<Frame>& frames, const PrepareOptions& options,
                                          double dataset_min_range_m) {
  options.occupancy.validate();
  std::vector<PreparedFrame> prepared(frames.size());
  // An exception must not leave an OpenMP region: keep each frame's, rethrow the first.
  std::vector<std::exception_ptr> errors(frames.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t k = 0; k < static_cast<std::int64_t>(frames.size()); ++k) {
    try {
      prepared[k] = prepare_frame(frames[k], options, dataset_min_range_m);
    } catch (...) {
      errors[k] = std::current_exception();
    }
  }
  for (const std::exception_ptr& error : errors)
    if (error) std::rethrow_exception(error);
  return prepared;
}

}  // namespace liraco
