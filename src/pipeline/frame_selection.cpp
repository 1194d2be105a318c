#include "liraco/pipeline/frame_selection.hpp"

#include "liraco/occupancy/occupancy_grid.hpp"
#include "liraco/occupancy/sweep_structure.hpp"
#include "liraco/util/input_error.hpp"

namespace liraco {

std::function<double(const RadarSweep&, double)> structure_frame_score(const OccupancyOptions& occupancy) {
  occupancy.validate();
  return [occupancy](const RadarSweep& sweep, double radar_min_range_m) {
    try {
      return sweep_structure_score(build_occupancy_grid(sweep, occupancy, radar_min_range_m));
    } catch (const InputError&) {
      return 0.0;
    }
  };
}

}  // namespace liraco
