#include "liraco/cost/cost_fingerprint.hpp"

#include <bit>
#include <cstdint>
#include <sstream>

namespace liraco {

std::string cost_fingerprint(const ExtrinsicObjective& cost, const Eigen::Isometry3d& T_radar_lidar, double time_offset_s) {
  const CostValue value = cost.evaluate_at(T_radar_lidar, time_offset_s);
  std::ostringstream out;
  out << cost.sweep_of_frame().size() << ',' << cost.point_count() << ',' << std::hex << std::bit_cast<std::uint64_t>(value.phi)
      << ',' << std::bit_cast<std::uint64_t>(value.band_weight) << ','
      << std::bit_cast<std::uint64_t>(value.objective(cost.options())) << ',' << value.contained_points;
  return out.str();
}

}  // namespace liraco
