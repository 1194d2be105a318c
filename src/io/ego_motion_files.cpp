#include "liraco/io/ego_motion_files.hpp"

#include <cmath>

#include "liraco/io/csv_table.hpp"
#include "liraco/io/input_error.hpp"
#include "liraco/motion/planar_motion.hpp"

namespace liraco {

EgoMotionByRadarTime load_orr_radar_odometry(const std::string& path) {
  const CsvTable table = load_csv_table(path);
  const std::size_t source = table.column("source_timestamp");
  const std::size_t destination = table.column("destination_timestamp");
  const std::size_t x = table.column("x"), y = table.column("y"), z = table.column("z");
  const std::size_t yaw = table.column("yaw");
  const std::size_t radar_time = table.column("source_radar_timestamp");
  EgoMotionByRadarTime motions;
  for (const auto& row : table.rows) {
    const double dt_s = (row[source] - row[destination]) * 1e-6;
    if (!(dt_s > 0.0)) throw InputError(path, "a row has source_timestamp <= destination_timestamp");
    EgoMotion motion = twist_from_relative_pose(row[x], row[y], row[yaw], dt_s);
    motion.vz_mps = row[z] / dt_s;
    motion.speed_mps = std::sqrt(motion.speed_mps * motion.speed_mps + motion.vz_mps * motion.vz_mps);
    motions[static_cast<std::int64_t>(row[radar_time])] = motion;
  }
  return motions;
}

EgoMotionByRadarTime load_boreas_radar_poses(const std::string& path) {
  const CsvTable table = load_csv_table(path);
  const std::size_t time = table.column("GPSTime");
  const std::size_t ve = table.column("vel_east"), vn = table.column("vel_north"),
                    vu = table.column("vel_up");
  const std::size_t wz = table.column("angvel_z");
  EgoMotionByRadarTime motions;
  for (const auto& row : table.rows) {
    EgoMotion motion;
    motion.speed_mps = std::sqrt(row[ve] * row[ve] + row[vn] * row[vn] + row[vu] * row[vu]);
    motion.vx_mps = motion.speed_mps;  // forward speed; the heading is not needed per sweep
    motion.yaw_rate_radps = row[wz];  // a body rate about the radar's own z axis
    motions[static_cast<std::int64_t>(row[time])] = motion;
  }
  return motions;
}

}  // namespace liraco
