#include "engine_cli.hpp"

#include <algorithm>
#include <cmath>

namespace liraco::app {

void EngineCli::add_to(CLI::App& command) {
  OccupancyOptions& occ = prepare.occupancy;
  command.add_option("--v-th", occ.v_threshold, "intensity above which a cell is occupied (0-255)")->capture_default_str();
  command.add_option("--w-th", occ.w_threshold, "intensity above which a cell weighs strong_weight")->capture_default_str();
  command.add_option("--weak-weight", occ.weak_weight, "weight of cells in (V_th, W_th]")->capture_default_str();
  command.add_option("--strong-weight", occ.strong_weight, "weight of cells above W_th")->capture_default_str();
  command.add_option("--vertical-beamwidth", occ.vertical_beamwidth_deg, "dB_V [deg]")->capture_default_str();
  command.add_option("--horizontal-beamwidth", occ.horizontal_beamwidth_deg, "dB_H [deg]")->capture_default_str();
  command.add_option("--max-range", occ.max_range_m, "radar crop [m]")->capture_default_str();
  min_range_option = command.add_option("--min-range", min_range_m, "radar minimum range [m] (default: the dataset's)");
  command.add_option("--restrainer", restrainer, "height restrainer: parabolic, paper, box or authors ((h/2)^2 / ((h/2)^2 + z^2))")->capture_default_str();
  command.add_option("--objective", objective,
                     "what the searches maximise: phi (the paper's), normalised (phi / in-band weight) or coverage "
                     "(occupied radar cells covered minus empty ones covered)")
      ->capture_default_str();
  command.add_flag("--normalised", normalised, "the same as --objective normalised");
  command.add_option("--coverage-saturation", cost.coverage.saturation_weight,
                     "coverage: a cell holding LiDAR weight S counts 1 - exp(-S / this)")->capture_default_str();
  command.add_option("--false-alarm-weight", cost.coverage.false_alarm_weight,
                     "coverage: the cost of a covered empty cell against an occupied one")->capture_default_str();
  command.add_option("--lidar-min-range", prepare.lidar.min_range_m, "drop LiDAR points nearer than this [m]")->capture_default_str();
  command.add_option("--lidar-max-range", prepare.lidar.max_range_m, "drop LiDAR points farther than this [m]");
  command.add_flag("--no-ground-removal", no_ground_removal, "keep ground points");
  command.add_flag("--beam-density-weighting", prepare.lidar.beam_density_weighting,
                   "weigh each LiDAR point by its ring's elevation spacing (undoes dense-ring bias; not the paper's cost)");
  command.add_option("--index", index, "containment index: auto, polar or embree")->capture_default_str();
  command.add_option("--motion-compensation", motion_compensation_text,
                     "on: pose each radar row by its time and deskew the LiDAR (needs ego-motion; one frame per "
                     "scan); off; auto: on when the vehicle moves")
      ->capture_default_str();
  command.add_option("--lidar-time-offset-ms", time_offset_ms,
                     "the LiDAR scans were taken this long after their stamps (radar clock) [ms]")->capture_default_str();
  command.add_option("--threads", cost.num_threads, "OpenMP threads (0: all)")->capture_default_str();
}

void EngineCli::resolve() {
  cost.restrainer = restrainer_from_name(restrainer);
  cost.objective = objective_from_name(objective);
  if (normalised) {
    if (cost.objective == Objective::kCoverage) throw std::invalid_argument("--normalised contradicts --objective coverage");
    cost.objective = Objective::kNormalised;
  }
  prepare.index = index_kind_from_name(index);
  prepare.lidar.ground.enabled = !no_ground_removal;
  if (min_range_option != nullptr && min_range_option->count() > 0) {
    if (!(min_range_m >= 0.0 && min_range_m < prepare.occupancy.max_range_m))
      throw std::invalid_argument("--min-range must be >= 0 and below --max-range");
    prepare.occupancy.min_range_m = min_range_m;
  }
  motion_compensation = motion_compensation_from_name(motion_compensation_text);
  cost.lidar_time_offset_s = time_offset_ms * 1e-3;
  validate();
}

nlohmann::json EngineCli::to_json() const {
  const OccupancyOptions& occ = prepare.occupancy;
  return {{"v_threshold", occ.v_threshold},
          {"w_threshold", occ.w_threshold},
          {"weak_weight", occ.weak_weight},
          {"strong_weight", occ.strong_weight},
          {"vertical_beamwidth_deg", occ.vertical_beamwidth_deg},
          {"horizontal_beamwidth_deg", occ.horizontal_beamwidth_deg},
          {"max_range_m", occ.max_range_m},
          {"min_range_m", occ.min_range_m ? nlohmann::json(*occ.min_range_m) : nlohmann::json("dataset default")},
          {"restrainer", restrainer},
          {"objective", objective_name(cost.objective)},
          {"coverage_saturation", cost.coverage.saturation_weight},
          {"false_alarm_weight", cost.coverage.false_alarm_weight},
          {"ground_removal", prepare.lidar.ground.enabled},
          {"beam_density_weighting", prepare.lidar.beam_density_weighting},
          {"lidar_min_range_m", prepare.lidar.min_range_m},
          {"ground_removal_seed", static_cast<double>(prepare.lidar.ground.seed)},
          {"lidar_max_range_m", std::isfinite(prepare.lidar.max_range_m) ? nlohmann::json(prepare.lidar.max_range_m) : nlohmann::json("none")},
          {"index_requested", index},
          {"motion_compensation_requested", motion_compensation_text},
          {"motion_compensation", prepare.motion.compensate},
          {"lidar_time_offset_ms", time_offset_ms}};
}

CostFunction build_cost(const Dataset& dataset, EngineCli& engine) {
  engine.resolve();
  return build_cost_function(dataset, engine);
}

}  // namespace liraco::app
