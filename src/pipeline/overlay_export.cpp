#include "liraco/pipeline/overlay_export.hpp"

#include <filesystem>

#include "liraco/io/hdf5_file.hpp"

namespace liraco {
namespace {

void write_matrix(Hdf5File& file, const std::string& name, const Eigen::Isometry3d& T) {
  file.create_double_dataset(name, {4, 4});
  for (int r = 0; r < 4; ++r) file.write_double_row(name, static_cast<std::size_t>(r), {T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
}

}  // namespace

void write_overlay_file(const std::string& path, const RadarSweep& sweep, const PreparedFrame& frame,
                        const OccupancyOptions& occupancy, const OverlayExtrinsics& extrinsics) {
  PendingOutput output(path);
  {
    Hdf5File file = Hdf5File::create_output(output);
    file.create_group("/radar");
    const int bins = std::min(sweep.num_bins, frame.grid->num_bins);
    file.create_uint8_dataset("/radar/power", {static_cast<hsize_t>(sweep.num_rows), static_cast<hsize_t>(bins)});
    for (int row = 0; row < sweep.num_rows; ++row) {
      const auto begin = sweep.power.begin() + static_cast<std::ptrdiff_t>(row) * sweep.num_bins;
      file.write_uint8_row("/radar/power", static_cast<std::size_t>(row), std::vector<std::uint8_t>(begin, begin + bins));
    }
    file.create_double_dataset("/radar/row_centre_azimuth_rad", {static_cast<hsize_t>(sweep.num_rows)});
    file.write_double_row("/radar/row_centre_azimuth_rad", 0, frame.grid->row_centre_rad);
    file.set_attribute("/radar", "source", sweep.source_path);
    file.set_attribute("/radar", "resolution_m", sweep.range.resolution_m);
    file.set_attribute("/radar", "range_offset_m", sweep.range.offset_m);
    file.set_attribute("/radar", "bin_centre_fraction", sweep.range.bin_centre_fraction);
    file.set_attribute("/radar", "v_threshold", occupancy.v_threshold);
    file.set_attribute("/radar", "w_threshold", occupancy.w_threshold);
    file.set_attribute("/radar", "vertical_beamwidth_deg", occupancy.vertical_beamwidth_deg);
    file.set_attribute("/radar", "max_range_m", occupancy.max_range_m);
    file.create_group("/lidar");
    file.create_double_dataset("/lidar/points_lidar", {frame.size(), 3});
    std::vector<double> points;
    points.reserve(3 * frame.size());
    // A motion-compensated frame's deskew acts after the extrinsic; carried back into the LiDAR
    // frame through the estimate, it is exact for the estimate's panel and close for the others.
    const bool deskewed = frame.deskewed();
    const Eigen::Isometry3d T_lidar_radar = extrinsics.estimate.inverse();
    for (std::size_t i = 0; i < frame.size(); ++i) {
      const Eigen::Vector3d p = deskewed ? Eigen::Vector3d(T_lidar_radar * frame.radar_point(i, extrinsics.estimate))
                                         : Eigen::Vector3d(frame.x_m[i], frame.y_m[i], frame.z_m[i]);
      points.insert(points.end(), {p.x(), p.y(), p.z()});
    }
    file.write_all_doubles("/lidar/points_lidar", points);
    file.set_attribute("/lidar", "deskew", std::string(deskewed ? "through the estimate's extrinsic" : "none"));
    file.create_group("/extrinsics");
    write_matrix(file, "/extrinsics/T_radar_lidar_initial", extrinsics.initial);
    write_matrix(file, "/extrinsics/T_radar_lidar_estimate", extrinsics.estimate);
    if (extrinsics.truth) write_matrix(file, "/extrinsics/T_radar_lidar_truth", *extrinsics.truth);
  }
  output.commit();
}

}  // namespace liraco
