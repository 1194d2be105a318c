#pragma once
// Roll, pitch and t_z refined on the echo objective (cost/echo_correlation.hpp) from the
// estimate of the main search, with yaw, t_x and t_y held there (docs/design.md, "Height
// refinement"). The band objectives place yaw and the horizontal translation to millimetres but
// their height parameters follow where objects end about the band; the echo objective weighs
// every point by the beam's smooth pattern instead.
//
// Its sigma per refined parameter is
//
//   sqrt(resampling^2 + model^2 + tilt^2 + extra^2)
//
//   resampling  the sandwich over the image's azimuth sectors (scene parts, pooled over sweeps:
//               the sweeps of a stationary rig all see the same scene), t-scaled
//   model       the largest move of the optimum when the beam is 0.78x or 1.33x as wide or flat
//   tilt        the larger move when the beam is tilted by +-tilt_sigma_deg in its housing (a
//               cone: it moves t_z by the range it scores at, and roll and pitch where that range
//               differs from side to side or front to back, as in a street)
//   extra       what no variant shows (the LiDAR's ring spacing), as the main search's model
//               spread gives it
#include <array>
#include <string>
#include <vector>

#include "liraco/cost/echo_correlation.hpp"
#include "liraco/geometry/extrinsic.hpp"
#include "liraco/search/uncertainty.hpp"

namespace liraco {

struct EchoRefinementOptions {
  double bound_deg = 3.0;  // bounds around the start
  double bound_m = 0.5;
  double step_deg = 0.25;  // the optimiser's first steps, and the curvature design's
  double step_m = 0.05;
  int max_evaluations = 400;  // per fit
  void validate() const;      // throws std::invalid_argument
};

struct EchoVariantFit {
  EchoBeam beam;
  Xi xi{};
  double objective = 0.0;
};

struct EchoRefinement {
  std::vector<int> parameters;  // the refined xi entries: roll, pitch, t_z unless locked
  Xi start_xi{}, xi{};
  double start_objective = 0.0, objective = 0.0;
  Uncertainty uncertainty;  // curvature and the resampling over sectors at xi
  // Per xi entry: the resampling sigma (the curvature's where no resampling could be formed).
  std::array<double, 6> resampling_sigma{};
  std::vector<EchoVariantFit> variants;  // the beam shapes, then the two tilts
  std::array<double, 6> model_sigma{};   // the largest |variant optimum - xi| over the beam shapes
  std::array<double, 6> tilt_sigma{};    // the larger |tilted optimum - xi|
  std::array<double, 6> extra_sigma{};   // as given
  std::array<double, 6> sigma{};         // the reported sigma of the refined ones (inf: unbounded)
  std::size_t frames = 0, points = 0;
  EchoOptions echo;  // the objective's options (its beam: the model's)
  int evaluations = 0;
};

// The parameters the refinement moves: roll, pitch and t_z, less the locked ones.
std::vector<int> echo_parameters(const std::array<bool, 6>& locked);

// Refines from `xi` (the main search's estimate). `tilt_sigma_deg`: the antenna's unknown tilt in
// its housing, 1 sigma, the tilted fits' offset (0: none; as --antenna-tilt-sigma, which
// model_spread.hpp checks); `extra_sigma` per xi entry joins the sigma in quadrature.
EchoRefinement refine_heights(const EchoCorrelation& echo, const MountRotation& mount, const Xi& xi,
                              const std::array<bool, 6>& locked, double tilt_sigma_deg,
                              const std::array<double, 6>& extra_sigma,
                              const EchoRefinementOptions& options = {});

}  // namespace liraco
