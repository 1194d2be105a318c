#pragma once
// What a resumable command's checkpoint is keyed by: a rerun resumes only when nothing that
// changes its results differs.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include <Eigen/Geometry>

#include "liraco/cost/cost_function.hpp"

namespace liraco::app {

// Every option of `command` as parsed, defaults included, but those that cannot change a result
// (--threads, --out, --force), the liraco version, and `data_fingerprint`.
std::uint64_t run_digest(const CLI::App& command, const std::string& data_fingerprint);

// The data and cost settings as one evaluation sees them: frames, points and the exact cost at
// `T_radar_lidar` (a changed file or cost setting changes it).
std::string cost_fingerprint(const CostFunction& cost, const Eigen::Isometry3d& T_radar_lidar);

}  // namespace liraco::app
