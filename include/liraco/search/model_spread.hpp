#pragma once
// How far the estimate moves when the cost's model of the sensors changes within what real
// sensors differ in: the same data, other plausible models (the radar's elevation beam narrower
// or wider, its response flat instead of peaked, the LiDAR's points weighed by the surface they
// stand for), each refined from the estimate. Their spread is the model-induced part of the
// uncertainty: it is bias the data cannot reveal through any resampling, and it is largest
// exactly where a calibration leans on the model (roll, pitch, t_z through the beam's edges).
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "liraco/cost/cost_function.hpp"
#include "liraco/search/calibration.hpp"
#include "liraco/util/task_farm.hpp"

namespace liraco {

// The alternative models, built one at a time (each is a whole cost function; holding them all
// would multiply the memory). `build(v, estimate)` may share the estimate's prepared frames where
// the variant changes only how they are scored.
struct ModelVariants {
  std::vector<std::string> names;
  std::function<CostFunction(std::size_t, const CostFunction& estimate)> build;
  bool empty() const { return names.empty(); }
};

struct ModelVariantFit {
  std::string name;
  Xi climbed_xi{};         // the climb's end from the estimate
  Xi xi{};                 // polished from there: the variant's optimum
  double objective = 0.0;  // the variant's own objective at its optimum
  int evaluations = 0;
};

// The antenna's tilt in its housing (up to +-0.5 deg on real units, and no cost models it) lifts
// the beam by r tan(tilt) at range r: a cone, which no rotation of the LiDAR mimics, so t_z
// absorbs it at the range of the points that score. Its sigma: that range times tan of the
// tilt's standard deviation (0.5 / sqrt(3) deg: uniform over +-0.5).
constexpr double kAntennaTiltSigmaDeg = 0.2887;
// Throws std::invalid_argument (naming --antenna-tilt-sigma) outside 0 to 5 deg.
void check_antenna_tilt_sigma(double sigma_deg);

struct ModelSpread {
  std::vector<ModelVariantFit> fits;
  double scoring_range_m = 0.0;  // the mean range of the contained points, weighted by their cell weight
  double tilt_tz_sigma = 0.0;    // scoring_range_m * tan(tilt sigma), folded into sigma[5]
  // The LiDAR's ring spacing where it scores (ring_spacing.hpp) and the sigma of a bias uniform
  // over half of it each way: folded into roll's and pitch's sigma, and at the scoring range
  // into t_z's.
  double ring_spacing_deg = 0.0;
  double ring_sigma_deg = 0.0;
  double ring_tz_sigma = 0.0;
  // The largest |variant optimum - estimate| per parameter over every climbed and polished end
  // (0 locked): the variants span the
  // plausible models, so the answer under any of them lies within this; an RMS would let the
  // others' agreement hide the one model that disagrees.
  std::array<double, 6> sigma{};
  int evaluations = 0;
};

// Each variant refined from `xi` (free parameters and bounds as in `calibration` around xi): a
// climb of at most `max_evaluations`, then calibrate's polish rounds from its end (objectives
// other than phi), no phi stage: the variant's own optima next to the estimate.
// `cost` (the estimate's own) gives the scoring range for the tilt term, `tilt_sigma_deg` the
// tilt's standard deviation (0: the antenna is known to be level).
// The NLopt evaluations each variant's climb and its polish may take.
constexpr int kModelFitEvaluations = 600;

// The variants' fits are the farm's tasks; every process gets the same spread.
ModelSpread fit_model_variants(const CostFunction& cost, const ModelVariants& variants, const MountRotation& mount,
                               const Xi& xi, const CalibrationOptions& calibration,
                               double tilt_sigma_deg = kAntennaTiltSigmaDeg, int max_evaluations = kModelFitEvaluations,
                               const TaskFarm& farm = serial_task_farm());

// The mean horizontal range in the radar frame of the points inside a frustum at T, weighted by
// the frustum's weight.
double scoring_range_m(const CostFunction& cost, const Eigen::Isometry3d& T_radar_lidar);

}  // namespace liraco
