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

#include "liraco/cost/cost_function.hpp"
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
};

// Thresholds above which a parameter is flagged as poorly constrained.
struct ConstraintThresholds {
  double sigma_deg = 0.3;
  double sigma_m = 0.05;
};

// Fits the quadratic to samples (offsets from the optimum in xi units, objective values).
Uncertainty fit_uncertainty(const std::vector<int>& parameters, const std::vector<Eigen::VectorXd>& offsets,
                            const std::vector<double>& values, const ConstraintThresholds& thresholds = {});

// Samples the cost on a central composite design around xi (axial +-s, +-2s, and +-s corner
// pairs) over the free parameters and fits it. Each parameter's s is the smallest of
// step/8 .. 4 step (doubling; step = step_deg or step_m) at which the cost drops by 2%.
Uncertainty estimate_uncertainty(const CostFunction& cost, const MountRotation& mount, const Xi& xi,
                                 const std::vector<int>& parameters, double step_deg = 0.5, double step_m = 0.1,
                                 const ConstraintThresholds& thresholds = {});

}  // namespace liraco
