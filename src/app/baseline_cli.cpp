#include "baseline_cli.hpp"

namespace liraco::app {

void add_baseline_options(CLI::App& command, BaselineOptions& o, bool with_v_threshold) {
  command.add_option("--bev-resolution", o.grid.resolution_m, "bird's-eye pixel size of tm and fmt [m]")
      ->capture_default_str();
  command
      .add_option("--bev-extent", o.grid.half_extent_m, "bird's-eye images reach +- this from the radar [m]")
      ->capture_default_str();
  command.add_option("--band", o.band_m, "LiDAR points within this of the radar's plane make its image [m]")
      ->capture_default_str();
  command.add_option("--max-shift", o.max_shift_m, "tm searches +- this [m]")->capture_default_str();
  if (with_v_threshold)
    command.add_option("--v-th", o.v_threshold, "radar cells above this are occupied (0-255)")
        ->capture_default_str();
  command.add_option("--icp-iterations", o.icp.iterations, "ICP iterations")->capture_default_str();
  command.add_option("--icp-max-distance", o.icp.max_distance_m, "ICP's first correspondence gate [m]")
      ->capture_default_str();
}

void check_baseline_options(const BaselineOptions& o) {
  if (!(o.grid.resolution_m >= 0.05 && o.grid.resolution_m <= 2.0))
    throw std::invalid_argument("--bev-resolution must be in [0.05, 2] m");
  if (!(o.grid.half_extent_m >= 5.0 && o.grid.half_extent_m <= 300.0))
    throw std::invalid_argument("--bev-extent must be in [5, 300] m");
  if (o.grid.size() > 4096)
    throw std::invalid_argument("--bev-extent / --bev-resolution: images beyond 4096 pixels a side");
  if (!(o.band_m > 0.0 && o.band_m <= 50.0)) throw std::invalid_argument("--band must be in (0, 50] m");
  if (!(o.max_shift_m > 0.0 && 2.0 * o.max_shift_m / o.grid.resolution_m + 8 < o.grid.size()))
    throw std::invalid_argument("--max-shift must be positive and well inside the bird's-eye image");
  if (!(o.v_threshold >= 0.0 && o.v_threshold < 255.0))
    throw std::invalid_argument("--v-th must be in [0, 255)");
  if (o.icp.iterations < 1 || o.icp.iterations > 1000)
    throw std::invalid_argument("--icp-iterations must be 1 to 1000");
  if (!(o.icp.max_distance_m > 0.0 && o.icp.max_distance_m <= 100.0))
    throw std::invalid_argument("--icp-max-distance must be in (0, 100] m");
}

}  // namespace liraco::app
