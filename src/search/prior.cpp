#include "liraco/search/prior.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "liraco/util/checked_number.hpp"

namespace liraco {

bool GaussianPrior::empty() const {
  for (bool g : given)
    if (g) return false;
  return true;
}

GaussianPrior parse_prior(const std::string& text) {
  GaussianPrior prior;
  std::stringstream stream(text);
  std::string entry;
  while (std::getline(stream, entry, ',')) {
    if (entry.empty()) continue;
    const auto equals = entry.find('='), colon = entry.find(':');
    if (equals == std::string::npos || colon == std::string::npos || colon < equals)
      throw std::invalid_argument("--prior: '" + entry + "' is not NAME=VALUE:SIGMA (e.g. z=0.21:0.05)");
    const int k = xi_param_from_name(entry.substr(0, equals));
    if (k < 0) throw std::invalid_argument("--prior: unknown parameter in '" + entry + "' (roll pitch yaw x y z)");
    if (prior.given[k]) throw std::invalid_argument("--prior: '" + entry.substr(0, equals) + "' given twice");
    const auto value = parse_finite_number(entry.substr(equals + 1, colon - equals - 1));
    const auto sigma = parse_finite_number(entry.substr(colon + 1));
    const double limit = xi_param_is_angle(k) ? kMaxExtrinsicAngleDeg : kMaxExtrinsicTranslationM;
    if (!value || std::abs(*value) > limit)
      throw std::invalid_argument("--prior: the value in '" + entry + "' must be a finite number within +-" +
                                  std::to_string(static_cast<int>(limit)));
    if (!sigma || !(*sigma > 0.0) || *sigma > limit)
      throw std::invalid_argument("--prior: the sigma in '" + entry + "' must be a positive finite number");
    prior.given[k] = true;
    prior.mean[k] = *value;
    prior.sigma[k] = *sigma;
  }
  if (prior.empty()) throw std::invalid_argument("--prior: no parameter given (e.g. roll=0:1,z=0.21:0.05)");
  return prior;
}

PriorFusion fuse_prior(const Xi& data_xi, const Xi& data_sigma, const Eigen::MatrixXd& correlation,
                       const std::array<bool, 6>& locked, const GaussianPrior& prior) {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  PriorFusion out;
  out.data_xi = out.map_xi = data_xi;
  out.data_sigma = out.map_sigma = data_sigma;
  std::vector<int> free, bounded;  // bounded: finite positive data sigma
  for (int k = 0; k < 6; ++k) {
    if (locked[k]) {
      out.map_sigma[k] = 0.0;
      continue;
    }
    free.push_back(k);
    if (std::isfinite(data_sigma[k]) && data_sigma[k] > 0.0) bounded.push_back(k);
  }
  const int n = static_cast<int>(free.size());
  if (n == 0) return out;
  // The data's information over the bounded parameters; none for the unbounded ones.
  Eigen::MatrixXd information = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd x_data(n), weighted = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) x_data(i) = data_xi[free[i]];
  {
    const int m = static_cast<int>(bounded.size());
    Eigen::MatrixXd covariance(m, m);
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) {
        const double r = a == b ? 1.0 : std::clamp(correlation(bounded[a], bounded[b]), -0.99, 0.99);
        covariance(a, b) = r * data_sigma[bounded[a]] * data_sigma[bounded[b]];
      }
    const Eigen::MatrixXd inverse = m > 0 ? Eigen::MatrixXd(covariance.ldlt().solve(Eigen::MatrixXd::Identity(m, m)))
                                          : Eigen::MatrixXd();
    const auto position = [&](int k) { return static_cast<int>(std::find(free.begin(), free.end(), k) - free.begin()); };
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) information(position(bounded[a]), position(bounded[b])) = inverse(a, b);
  }
  weighted = information * x_data;
  for (int i = 0; i < n; ++i)
    if (prior.given[free[i]]) {
      const double w = 1.0 / (prior.sigma[free[i]] * prior.sigma[free[i]]);
      information(i, i) += w;
      weighted(i) += w * prior.mean[free[i]];
    }
  // Parameters with neither data nor prior information keep the data's value, unbounded.
  std::vector<int> informed;
  for (int i = 0; i < n; ++i)
    if (information(i, i) > 0.0) informed.push_back(i);
  const int q = static_cast<int>(informed.size());
  Eigen::MatrixXd sub(q, q);
  Eigen::VectorXd rhs(q);
  for (int a = 0; a < q; ++a) {
    rhs(a) = weighted(informed[a]);
    for (int b = 0; b < q; ++b) sub(a, b) = information(informed[a], informed[b]);
  }
  const Eigen::MatrixXd posterior = sub.ldlt().solve(Eigen::MatrixXd::Identity(q, q));
  const Eigen::VectorXd map = posterior * rhs;
  for (int a = 0; a < q; ++a) {
    const int k = free[informed[a]];
    out.map_xi[k] = map(a);
    out.map_sigma[k] = std::sqrt(std::max(0.0, posterior(a, a)));
  }
  for (int i = 0; i < n; ++i)
    if (information(i, i) <= 0.0) out.map_sigma[free[i]] = kInfinity;
  for (int k = 0; k < 6; ++k) out.moved_by_prior[k] = out.map_xi[k] - out.data_xi[k];
  return out;
}

}  // namespace liraco
