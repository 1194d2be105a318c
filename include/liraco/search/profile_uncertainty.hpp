#pragma once
// Profile intervals: how far one parameter can move from the optimum, the others re-optimised,
// before the best objective falls by more than the cost's roughness -- the range of answers as good
// as the estimate. Along a ridge (roll against t_x, t_z along walls) the curvature at the peak
// is sharp across the ridge but the profile is flat along it; the profile sees that.
//
// Each parameter is stepped out both ways in steps growing by sqrt(2) (0.25 .. 8 deg; 0.05 ..
// 1.6 m), held there while the other free parameters are refined locally from the previous
// step's solution on that side (continuation: the profile follows a ridge as it bends); the interval
// ends where the profile crosses the floor between the last step within the tolerance and the
// first beyond it (interpolated in the square root of the drop: exact for a quadratic), or at the
// farthest step back within it (probed past the first failure at every other step and the
// last) -- a separate basin as good as the optimum.
#include <array>
#include <functional>
#include <vector>

#include "liraco/search/calibration.hpp"
#include "liraco/search/uncertainty.hpp"
#include "liraco/util/task_farm.hpp"

namespace liraco {

struct ProfileOptions {
  double tolerance = 0.03;  // share of the peak objective
  double first_step_deg = 0.25;
  double first_step_m = 0.05;
  double growth = 1.4142135623730951;  // each step sqrt(2) the last
  int steps = 11;                      // each way (0.25 .. 8 deg, 0.05 .. 1.6 m)
  int evaluations_per_point = 150;  // the local refinement at each step
};

struct ProfileInterval {
  double lower_offset = 0.0;  // <= 0, in xi units
  double upper_offset = 0.0;  // >= 0
  bool open_lower = false;    // still within the tolerance at the last step
  bool open_upper = false;
  double half_width() const { return 0.5 * (upper_offset - lower_offset); }
};

struct ProfileResult {
  std::array<ProfileInterval, 6> interval{};  // for locked parameters: empty
  double tolerance = 0.0;
  int evaluations = 0;
  Xi better_xi{};  // the best point seen if a profile step beat the optimum
  double better_objective = 0.0;
  bool found_better = false;
};

// One parameter's interval from `best_at(offset)`, the best objective with the parameter held at
// that offset from the optimum (`peak` at 0): steps first_step * growth^i, i < steps, each way;
// `floor` is the lowest objective still within the tolerance.
ProfileInterval profile_interval(const std::function<double(double)>& best_at, double first_step, double peak,
                                 double floor, int steps, double growth);

// The tolerance is twice the cost's own roughness at the peak (the curvature fit's residual RMS,
// as a share of the peak), within 1% .. 5%: differences below it are noise, not information.
ProfileOptions profile_options_for(const Uncertainty& curvature, double peak);

// `calibration` gives the algorithm, locks and bounds style; `peak` is the objective at xi.
// The free parameters' profiles are the farm's tasks; every process gets the same result.
ProfileResult profile_intervals(const ExtrinsicObjective& cost, const MountRotation& mount, const Xi& xi,
                                double peak, const CalibrationOptions& calibration,
                                const ProfileOptions& options = {}, const TaskFarm& farm = serial_task_farm());

}  // namespace liraco
