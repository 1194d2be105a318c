#include "liraco/pipeline/engine_settings.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace liraco {

MotionCompensation motion_compensation_from_name(const std::string& name) {
  if (name == "auto") return MotionCompensation::kAuto;
  if (name == "on") return MotionCompensation::kOn;
  if (name == "off") return MotionCompensation::kOff;
  throw std::invalid_argument("--motion-compensation must be auto, on or off");
}

const char* motion_compensation_name(MotionCompensation mode) {
  return mode == MotionCompensation::kAuto ? "auto" : mode == MotionCompensation::kOn ? "on" : "off";
}

void EngineSettings::validate() const {
  prepare.occupancy.validate();
  cost.coverage.validate();
  if (!(prepare.lidar.min_range_m >= 0.0) || !(prepare.lidar.max_range_m > prepare.lidar.min_range_m))
    throw std::invalid_argument("--lidar-min-range must be >= 0 and below --lidar-max-range");
  if (!std::isfinite(cost.lidar_time_offset_s) || std::abs(cost.lidar_time_offset_s) > 1.0)
    throw std::invalid_argument("--lidar-time-offset-ms must be finite and within +-1000 ms");
  if (cost.num_threads < 0 || cost.num_threads > kMaxThreads)
    throw std::invalid_argument("--threads must be 0 (all cores) to " + std::to_string(kMaxThreads));
}

bool dataset_moves(const Dataset& dataset) {
  constexpr double kMovingMps = 0.05;  // the paper's stationary threshold
  return std::any_of(dataset.frames.begin(), dataset.frames.end(), [](const Frame& frame) {
    return frame.ego_motion && frame.ego_motion->speed_mps > kMovingMps;
  });
}

CostFunction build_cost_function(const Dataset& dataset, EngineSettings& settings) {
  settings.validate();
  settings.prepare.motion.compensate = settings.motion_compensation == MotionCompensation::kOn ||
                                       (settings.motion_compensation == MotionCompensation::kAuto && dataset_moves(dataset));
  return CostFunction(prepare_frames(dataset, settings.prepare), settings.cost);
}

}  // namespace liraco
