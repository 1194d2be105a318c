#pragma once
// A Gaussian prior on some of the six parameters (CAD values with their tolerances) and the
// MAP estimate it gives with the data.
//
// The data's likelihood is taken as a Gaussian at the data's estimate with the reported
// covariance (the reported sigmas as marginals, correlated as the resampling covariance says):
// the Laplace approximation of the posterior. Its information and the prior's add, so
//   Sigma_map = (Sigma_data^-1 + Sigma_prior^-1)^-1,
//   xi_map    = Sigma_map (Sigma_data^-1 xi_data + Sigma_prior^-1 xi_prior);
// a parameter the data leave unbounded (infinite sigma) takes its information from the prior
// alone, and moves the others only through the prior. Every parameter's sigma shrinks; one the
// data pin down barely moves, one they do not moves to the prior.
#include <Eigen/Core>
#include <array>
#include <string>

#include "liraco/geometry/extrinsic.hpp"

namespace liraco {

struct GaussianPrior {
  std::array<bool, 6> given{};
  Xi mean{};
  Xi sigma{};  // deg / m, positive and finite where given
  bool empty() const;
};

// Parses "roll=0:1,pitch=0:1,z=0.21:0.05" (NAME=VALUE:SIGMA, deg / m); throws
// std::invalid_argument naming the bad entry ("--prior: ...").
GaussianPrior parse_prior(const std::string& text);

struct PriorFusion {
  Xi data_xi{}, map_xi{};
  Xi data_sigma{}, map_sigma{};  // inf: unbounded
  Xi moved_by_prior{};           // map_xi - data_xi
};

// `correlation`: 6 x 6 correlation of the data's estimate (identity where unknown); locked
// parameters (`locked`) stay as they are, with sigma 0.
PriorFusion fuse_prior(const Xi& data_xi, const Xi& data_sigma, const Eigen::MatrixXd& correlation,
                       const std::array<bool, 6>& locked, const GaussianPrior& prior);

}  // namespace liraco
