#pragma once
// A text that changes when the data or the cost settings do: frames, points and the exact cost
// at one extrinsic (what a resume checkpoint is keyed by beside the options).
#include <string>

#include <Eigen/Geometry>

#include "liraco/cost/extrinsic_objective.hpp"

namespace liraco {

std::string cost_fingerprint(const ExtrinsicObjective& cost, const Eigen::Isometry3d& T_radar_lidar, double time_offset_s = 0.0);

}  // namespace liraco
