#include "liraco/io/ego_motion_files.hpp"

#include <cmath>

#include "liraco/io/csv_table.hpp"
#include "liraco/util/input_error.hpp"
#include "liraco/motion/planar_motion.hpp"

namespace liraco {
namespace {

// What a road vehicle's radar can do between two sweeps; anything beyond is a broken file.
constexpr double kMaxSpeedMps = 100.0;
constexpr double kMaxYawRateRadps = 2.0 * 3.14159265358979323846;
constexpr double kMaxTimestampUs = 9.0e18;  // within int64

std::string line_of(const CsvTable& table, std::size_t row) {
  return "line " + std::to_string(row < table.line_numbers.size() ? table.line_numbers[row] : row + 2) + ": ";
}

std::int64_t checked_time_us(double value, const CsvTable& table, std::size_t row, const char* column) {
  if (!(value >= 1.0 && value < kMaxTimestampUs))
    throw InputError(table.source_path, line_of(table, row) + column + " is not a timestamp in microseconds");
  return static_cast<std::int64_t>(value);
}

void check_motion(const EgoMotion& motion, const CsvTable& table, std::size_t row) {
  const std::string line = line_of(table, row);
  if (!std::isfinite(motion.speed_mps) || motion.speed_mps > kMaxSpeedMps)
    throw InputError(table.source_path, line + "a speed beyond 100 m/s is not a vehicle's");
  if (!std::isfinite(motion.yaw_rate_radps) || std::abs(motion.yaw_rate_radps) > kMaxYawRateRadps)
    throw InputError(table.source_path, line + "a yaw rate beyond 360 deg/s is not a vehicle's");
}

}  // namespace

EgoMotionByRadarTime load_orr_radar_odometry(const std::string& path) {
  return orr_radar_odometry_from_table(load_csv_table(path));
}

EgoMotionByRadarTime load_boreas_radar_poses(const std::string& path) {
  return boreas_radar_poses_from_table(load_csv_table(path));
}

EgoMotionByRadarTime orr_radar_odometry_from_table(const CsvTable& table) {
  const std::string& path = table.source_path;
  const std::size_t source = table.column("source_timestamp");
  const std::size_t destination = table.column("destination_timestamp");
  const std::size_t x = table.column("x"), y = table.column("y"), z = table.column("z");
  const std::size_t yaw = table.column("yaw");
  const std::size_t radar_time = table.column("source_radar_timestamp");
  EgoMotionByRadarTime motions;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const std::vector<double>& row = table.rows[r];
    const double dt_s = static_cast<double>(checked_time_us(row[source], table, r, "source_timestamp") -
                                            checked_time_us(row[destination], table, r, "destination_timestamp")) * 1e-6;
    if (!(dt_s > 0.0)) throw InputError(path, "a row has source_timestamp <= destination_timestamp");
    EgoMotion motion = twist_from_relative_pose(row[x], row[y], row[yaw], dt_s);
    motion.vz_mps = row[z] / dt_s;
    motion.speed_mps = std::sqrt(motion.speed_mps * motion.speed_mps + motion.vz_mps * motion.vz_mps);
    check_motion(motion, table, r);
    motions[checked_time_us(row[radar_time], table, r, "source_radar_timestamp")] = motion;
  }
  return motions;
}

EgoMotionByRadarTime boreas_radar_poses_from_table(const CsvTable& table) {
  const std::size_t time = table.column("GPSTime");
  const std::size_t ve = table.column("vel_east"), vn = table.column("vel_north"),
                    vu = table.column("vel_up");
  const std::size_t wz = table.column("angvel_z");
  EgoMotionByRadarTime motions;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const std::vector<double>& row = table.rows[r];
    EgoMotion motion;
    motion.speed_mps = std::sqrt(row[ve] * row[ve] + row[vn] * row[vn] + row[vu] * row[vu]);
    motion.vx_mps = motion.speed_mps;  // forward speed; the heading is not needed per sweep
    motion.yaw_rate_radps = row[wz];  // a body rate about the radar's own z axis
    check_motion(motion, table, r);
    motions[checked_time_us(row[time], table, r, "GPSTime")] = motion;
  }
  return motions;
}

}  // namespace liraco
