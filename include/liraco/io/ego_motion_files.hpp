#pragma once
// Per-sweep ego-motion from the datasets' files, keyed by radar file timestamp [us].
#include <cstdint>
#include <map>
#include <string>

#include "liraco/data/frame.hpp"
#include "liraco/io/csv_table.hpp"

namespace liraco {

using EgoMotionByRadarTime = std::map<std::int64_t, EgoMotion>;

// ORR gt/radar_odometry.csv: the pose of each source sweep in the previous sweep's frame;
// the constant twist that carries the earlier frame to it over (source_timestamp -
// destination_timestamp), the exact SE(2) logarithm (motion/planar_motion.hpp).
EgoMotionByRadarTime load_orr_radar_odometry(const std::string& path);

// Boreas applanix/radar_poses.csv: GPSTime [us] = radar file time, ENU velocities and
// angular rates measured in the sensor frame (pyboreas DATA_REFERENCE), so angvel_z is the
// yaw rate about the radar's own (downward) z axis. The velocity is taken as the speed along
// the radar's x axis (forward; a car does not slip sideways at this scale).
EgoMotionByRadarTime load_boreas_radar_poses(const std::string& path);

// The same from a parsed table; every row checked (finite, a vehicle's speed and yaw rate,
// timestamps in microseconds), a fault an InputError naming the file and the line.
EgoMotionByRadarTime orr_radar_odometry_from_table(const CsvTable& table);
EgoMotionByRadarTime boreas_radar_poses_from_table(const CsvTable& table);

}  // namespace liraco
