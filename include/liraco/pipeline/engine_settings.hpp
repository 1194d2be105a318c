#pragma once
// What turns a dataset into a cost function: occupancy, LiDAR preprocessing, index, motion
// compensation and the cost's options, validated in one place, with the `auto` decision.
#include <string>

#include "liraco/cost/cost_function.hpp"
#include "liraco/io/dataset.hpp"

namespace liraco {

enum class MotionCompensation { kAuto, kOn, kOff };
MotionCompensation motion_compensation_from_name(const std::string& name);  // throws std::invalid_argument
const char* motion_compensation_name(MotionCompensation mode);

struct EngineSettings {
  PrepareOptions prepare;  // prepare.motion.compensate follows from motion_compensation and the data
  CostOptions cost;
  MotionCompensation motion_compensation = MotionCompensation::kAuto;
  // Throws std::invalid_argument naming the setting.
  void validate() const;
};

// Whether any frame's ego-motion is faster than the paper's stationary threshold (0.05 m/s).
bool dataset_moves(const Dataset& dataset);

// Validates the settings, decides `auto` compensation (on when the dataset moves), records the
// decision in `settings.prepare.motion.compensate` and prepares every frame.
CostFunction build_cost_function(const Dataset& dataset, EngineSettings& settings);

}  // namespace liraco
