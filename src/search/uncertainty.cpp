#include "liraco/search/uncertainty.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace liraco {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Terms of the quadratic: 1, d_i, d_i d_j (i <= j).
Eigen::VectorXd quadratic_terms(const Eigen::VectorXd& d) {
  const int n = static_cast<int>(d.size());
  Eigen::VectorXd terms(1 + n + n * (n + 1) / 2);
  int k = 0;
  terms(k++) = 1.0;
  for (int i = 0; i < n; ++i) terms(k++) = d(i);
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) terms(k++) = d(i) * d(j);
  return terms;
}

double sigma_of(double lambda, double roughness) {
  return lambda > 0.0 ? std::sqrt(2.0 * std::max(roughness, 1e-12) / lambda) : kInfinity;
}

}  // namespace

Uncertainty fit_uncertainty(const std::vector<int>& parameters, const std::vector<Eigen::VectorXd>& offsets,
                            const std::vector<double>& values, const ConstraintThresholds& thresholds) {
  const int n = static_cast<int>(parameters.size());
  const int terms = 1 + n + n * (n + 1) / 2;
  Eigen::MatrixXd A(static_cast<int>(offsets.size()), terms);
  Eigen::VectorXd b(static_cast<int>(offsets.size()));
  for (std::size_t s = 0; s < offsets.size(); ++s) {
    A.row(static_cast<int>(s)) = quadratic_terms(offsets[s]).transpose();
    b(static_cast<int>(s)) = values[s];
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  Uncertainty out;
  out.parameters = parameters;
  out.peak = c(0);
  const double dof = std::max(1.0, static_cast<double>(offsets.size() - terms));
  out.roughness = std::sqrt((A * c - b).squaredNorm() / dof);
  out.hessian = Eigen::MatrixXd::Zero(n, n);
  int k = 1 + n;
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) {
      const double coefficient = c(k++);
      out.hessian(i, j) = out.hessian(j, i) = i == j ? 2.0 * coefficient : coefficient;
    }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(-out.hessian);
  out.eigenvalues = solver.eigenvalues();
  out.eigenvectors = solver.eigenvectors();
  for (int e = 0; e < n; ++e) out.eigen_sigma.push_back(sigma_of(out.eigenvalues(e), out.roughness));
  // Marginal sigma: sqrt(2 delta [(-H)^-1]_ii) where -H is positive definite; a direction with
  // lambda <= 0 that involves parameter i leaves it unconstrained.
  for (int i = 0; i < n; ++i) {
    double variance = 0.0;
    bool unconstrained = false;
    for (int e = 0; e < n; ++e) {
      const double weight = out.eigenvectors(i, e) * out.eigenvectors(i, e);
      if (out.eigenvalues(e) <= 0.0) {
        unconstrained = unconstrained || weight > 0.05;
        continue;
      }
      variance += weight / out.eigenvalues(e);
    }
    const double sigma = unconstrained ? kInfinity : std::sqrt(2.0 * std::max(out.roughness, 1e-12) * variance);
    out.sigma.push_back(sigma);
    out.poorly_constrained.push_back(sigma > (xi_param_is_angle(parameters[i]) ? thresholds.sigma_deg : thresholds.sigma_m));
  }
  return out;
}

namespace {

// The smallest step (base/8 .. 4 base, doubling) at which the cost has dropped by 2% on
// average either side: the scale at which a quadratic describes the peak.
double adaptive_step(const CostFunction& cost, const MountRotation& mount, const Xi& xi, int parameter, double base,
                     double peak) {
  double step = base / 8.0;
  for (; step < 4.0 * base; step *= 2.0) {
    Xi plus = xi, minus = xi;
    plus[parameter] += step;
    minus[parameter] -= step;
    const double drop = peak - 0.5 * (cost.objective(T_from_xi(plus, mount)) + cost.objective(T_from_xi(minus, mount)));
    if (drop >= 0.02 * std::abs(peak)) break;
  }
  return step;
}

}  // namespace

Uncertainty estimate_uncertainty(const CostFunction& cost, const MountRotation& mount, const Xi& xi,
                                 const std::vector<int>& parameters, double step_deg, double step_m,
                                 const ConstraintThresholds& thresholds) {
  const int n = static_cast<int>(parameters.size());
  std::vector<Eigen::VectorXd> offsets;
  offsets.push_back(Eigen::VectorXd::Zero(n));
  const double peak = cost.objective(T_from_xi(xi, mount));
  std::vector<double> steps;
  for (int p : parameters) steps.push_back(adaptive_step(cost, mount, xi, p, xi_param_is_angle(p) ? step_deg : step_m, peak));
  auto step_of = [&](int i) { return steps[static_cast<std::size_t>(i)]; };
  for (int i = 0; i < n; ++i)
    for (double f : {-2.0, -1.0, 1.0, 2.0}) {
      Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
      d(i) = f * step_of(i);
      offsets.push_back(d);
    }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (double fi : {-1.0, 1.0})
        for (double fj : {-1.0, 1.0}) {
          Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
          d(i) = fi * step_of(i);
          d(j) = fj * step_of(j);
          offsets.push_back(d);
        }
  std::vector<double> values;
  for (const Eigen::VectorXd& d : offsets) {
    Xi sample = xi;
    for (int i = 0; i < n; ++i) sample[parameters[i]] += d(i);
    values.push_back(cost.objective(T_from_xi(sample, mount)));
  }
  return fit_uncertainty(parameters, offsets, values, thresholds);
}

}  // namespace liraco
