#pragma once
// Curvature of the cost at an optimum and what it says about uncertainty.
//
// A quadratic f(xi0 + d) ~ f0 + g.d + d' H d / 2 is fitted by least squares to samples around
// the optimum; the fit's residual RMS is the cost's roughness at that scale, delta. Directions
// in which the cost stays within delta of the peak are not determined by the data: along an
// eigen-direction of -H with eigenvalue lambda > 0 that half-width is sqrt(2 delta / lambda),
// reported as an approximate standard deviation; lambda <= 0 means no constraint at all.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "liraco/cost/extrinsic_objective.hpp"
#include "liraco/geometry/extrinsic.hpp"

namespace liraco {

struct Uncertainty {
  std::vector<int> parameters;        // which xi entries were analysed
  Eigen::MatrixXd hessian;            // d2 objective / d xi_i d xi_j (xi units)
  double roughness = 0.0;             // residual RMS of the quadratic fit (objective units)
  double peak = 0.0;                  // fitted value at the optimum
  std::vector<double> sigma;          // per parameter, approximate standard deviation (inf: none)
  std::vector<bool> poorly_constrained;
  Eigen::VectorXd eigenvalues;        // of -H, ascending
  Eigen::MatrixXd eigenvectors;       // columns
  std::vector<double> eigen_sigma;    // sqrt(2 delta / lambda), inf for lambda <= 0
  // The estimator's spread over resampled sweeps (empty when not computed: fewer than two
  // sweeps, or only values of the total were given). Each sweep's share of the objective gets
  // the same quadratic fit; its gradient g_s at the estimate is that sweep's influence, and
  // the sandwich (-H)^-1 J (-H)^-1 with J the covariance of the g_s (the infinitesimal
  // jackknife over sweeps) is the estimate's covariance. Neighbouring sweeps of a drive see the
  // same scene, so J is also formed from batches of 2, 4, ... consecutive sweeps (at least 5
  // batches) and each parameter takes the largest; a sigma is then scaled by t(0.975, batches-1)
  // / 1.96 so that two of them cover 95% with few sweeps too.
  std::vector<double> data_sigma;
  Eigen::MatrixXd data_covariance;
  int units = 0;   // the resampled units: sweeps, or sectors of them (kMinSweepUnits)
  int sweeps = 0;  // distinct radar sweeps (estimate_uncertainty; fit_uncertainty: = units)
};

// Fewer sweeps than this are too few to resample: each is cut into kSectorsPerSweep sectors
// (runs of points in direction order), and the units are the sectors (batched as sweeps are).
constexpr std::size_t kMinSweepUnits = 10;
constexpr int kSectorsPerSweep = 16;

// The 97.5% quantile of Student's t with `dof` degrees of freedom (dof >= 1).
double student_t975(int dof);

// Thresholds above which a parameter is flagged as poorly constrained.
struct ConstraintThresholds {
  double sigma_deg = 0.3;
  double sigma_m = 0.05;
};

// Fits the quadratic to samples (offsets from the optimum in xi units, objective values).
// `sweep_shares` (optional, one row per sample, one column per sweep: each sweep's share of the
// objective there, frame_shares summed per sweep) adds the resampling sigma.
Uncertainty fit_uncertainty(const std::vector<int>& parameters, const std::vector<Eigen::VectorXd>& offsets,
                            const std::vector<double>& values, const ConstraintThresholds& thresholds = {},
                            const Eigen::MatrixXd& sweep_shares = {});

// The offsets of a central composite design with these steps per parameter: the centre, then
// each axis at -2, -1, +1, +2 steps, then each pair's four corners at +-1 step.
std::vector<Eigen::VectorXd> central_composite_design(const std::vector<double>& steps);

// Samples the cost on a central composite design around xi (axial +-s, +-2s, and +-s corner
// pairs) over the free parameters and fits it. Each parameter's s is the smallest of
// step/8 .. 4 step (doubling; step = step_deg or step_m) at which the cost drops by 2%.
Uncertainty estimate_uncertainty(const ExtrinsicObjective& cost, const MountRotation& mount, const Xi& xi,
                                 const std::vector<int>& parameters, double step_deg = 0.5, double step_m = 0.1,
                                 const ConstraintThresholds& thresholds = {});

}  // namespace liraco
