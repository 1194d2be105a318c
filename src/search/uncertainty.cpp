#include "liraco/search/uncertainty.hpp"

#include <Eigen/Dense>
#include <algorithm>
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

// J from batches of `batch` consecutive sweeps' centred gradients (columns of `gradients`).
Eigen::MatrixXd batched_score_covariance(const Eigen::MatrixXd& gradients, int batch, int& batches) {
  const Eigen::Index sweeps = gradients.cols();
  const Eigen::VectorXd mean = gradients.rowwise().mean();
  batches = static_cast<int>(sweeps / batch);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(gradients.rows(), gradients.rows());
  for (int b = 0; b < batches; ++b) {
    const Eigen::Index first = static_cast<Eigen::Index>(b) * batch;
    // The last batch takes the remainder, so every sweep counts once.
    const Eigen::Index count = b + 1 == batches ? sweeps - first : batch;
    const Eigen::VectorXd score = gradients.middleCols(first, count).rowwise().sum() - static_cast<double>(count) * mean;
    J += score * score.transpose();
  }
  return J * (static_cast<double>(batches) / std::max(1, batches - 1));
}

// The sandwich covariance over sweeps; parameters that lean on an unconstrained direction of
// -H get an infinite sigma.
void add_resampling_sigma(const Eigen::MatrixXd& gradients, const std::vector<bool>& unconstrained, Uncertainty& out) {
  const int n = static_cast<int>(out.parameters.size());
  Eigen::MatrixXd inverse = Eigen::MatrixXd::Zero(n, n);
  for (int e = 0; e < n; ++e)
    if (out.eigenvalues(e) > 0.0) inverse += out.eigenvectors.col(e) * out.eigenvectors.col(e).transpose() / out.eigenvalues(e);
  out.units = out.sweeps = static_cast<int>(gradients.cols());
  out.data_sigma.assign(static_cast<std::size_t>(n), 0.0);
  out.data_covariance = Eigen::MatrixXd::Zero(n, n);
  for (int batch = 1; gradients.cols() / batch >= (batch == 1 ? 2 : 5); batch *= 2) {
    int batches = 0;
    const Eigen::MatrixXd covariance = inverse * batched_score_covariance(gradients, batch, batches) * inverse;
    const double scale = student_t975(batches - 1) / 1.959964;
    for (int i = 0; i < n; ++i) {
      const double sigma = scale * std::sqrt(std::max(0.0, covariance(i, i)));
      if (sigma > out.data_sigma[static_cast<std::size_t>(i)]) {
        out.data_sigma[static_cast<std::size_t>(i)] = sigma;
        out.data_covariance = scale * scale * covariance;
      }
    }
  }
  for (int i = 0; i < n; ++i)
    if (unconstrained[static_cast<std::size_t>(i)]) out.data_sigma[static_cast<std::size_t>(i)] = kInfinity;
}

}  // namespace

double student_t975(int dof) {
  static constexpr double kTable[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228};
  if (dof < 1) return kInfinity;
  if (dof <= 10) return kTable[dof - 1];
  const double v = dof;
  return 1.959964 + 2.3722 / v + 2.822 / (v * v);  // Cornish-Fisher: within 0.002 for dof > 10
}

Uncertainty fit_uncertainty(const std::vector<int>& parameters, const std::vector<Eigen::VectorXd>& offsets,
                            const std::vector<double>& values, const ConstraintThresholds& thresholds,
                            const Eigen::MatrixXd& sweep_shares) {
  const int n = static_cast<int>(parameters.size());
  const int terms = 1 + n + n * (n + 1) / 2;
  Eigen::MatrixXd A(static_cast<int>(offsets.size()), terms);
  Eigen::VectorXd b(static_cast<int>(offsets.size()));
  for (std::size_t s = 0; s < offsets.size(); ++s) {
    A.row(static_cast<int>(s)) = quadratic_terms(offsets[s]).transpose();
    b(static_cast<int>(s)) = values[s];
  }
  const auto qr = A.colPivHouseholderQr();
  const Eigen::VectorXd c = qr.solve(b);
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
  std::vector<bool> leans_on_flat;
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
    leans_on_flat.push_back(unconstrained);
    const double sigma = unconstrained ? kInfinity : std::sqrt(2.0 * std::max(out.roughness, 1e-12) * variance);
    out.sigma.push_back(sigma);
    out.poorly_constrained.push_back(sigma > (xi_param_is_angle(parameters[i]) ? thresholds.sigma_deg : thresholds.sigma_m));
  }
  if (sweep_shares.cols() >= 2 && sweep_shares.rows() == A.rows()) {
    const Eigen::MatrixXd coefficients = qr.solve(sweep_shares);
    add_resampling_sigma(coefficients.middleRows(1, n), leans_on_flat, out);
  }
  return out;
}

namespace {

// The smallest step (base/8 .. 4 base, doubling) at which the cost has dropped by 2% on
// average either side: the scale at which a quadratic describes the peak.
double adaptive_step(const ExtrinsicObjective& cost, const MountRotation& mount, const Xi& xi, int parameter, double base,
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

std::vector<Eigen::VectorXd> central_composite_design(const std::vector<double>& steps) {
  const int n = static_cast<int>(steps.size());
  std::vector<Eigen::VectorXd> offsets{Eigen::VectorXd::Zero(n)};
  for (int i = 0; i < n; ++i)
    for (double f : {-2.0, -1.0, 1.0, 2.0}) {
      Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
      d(i) = f * steps[static_cast<std::size_t>(i)];
      offsets.push_back(d);
    }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (double fi : {-1.0, 1.0})
        for (double fj : {-1.0, 1.0}) {
          Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
          d(i) = fi * steps[static_cast<std::size_t>(i)];
          d(j) = fj * steps[static_cast<std::size_t>(j)];
          offsets.push_back(d);
        }
  return offsets;
}

Uncertainty estimate_uncertainty(const ExtrinsicObjective& cost, const MountRotation& mount, const Xi& xi,
                                 const std::vector<int>& parameters, double step_deg, double step_m,
                                 const ConstraintThresholds& thresholds) {
  const int n = static_cast<int>(parameters.size());
  const double peak = cost.objective(T_from_xi(xi, mount));
  std::vector<double> steps;
  for (int p : parameters)
    steps.push_back(adaptive_step(cost, mount, xi, p, xi_param_is_angle(p) ? step_deg : step_m, peak));
  const std::vector<Eigen::VectorXd> offsets = central_composite_design(steps);
  // The resampled units: sweeps, or with fewer than kMinSweepUnits of them, sectors of each sweep.
  const std::vector<std::size_t> sweep = cost.sweep_of_frame();
  const std::size_t sweeps = sweep.empty() ? 0 : *std::max_element(sweep.begin(), sweep.end()) + 1;
  int sectors = sweeps >= kMinSweepUnits ? 1 : kSectorsPerSweep;
  std::vector<double> values;
  Eigen::MatrixXd shares;
  CostValue reference;
  for (std::size_t s = 0; s < offsets.size(); ++s) {
    Xi sample = xi;
    for (int i = 0; i < n; ++i) sample[parameters[i]] += offsets[s](i);
    const std::vector<CostValue> parts = cost.evaluate_sectors(T_from_xi(sample, mount), sectors);
    if (s == 0) shares = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(offsets.size()), static_cast<Eigen::Index>(sweeps * sectors));
    CostValue total;
    for (const CostValue& value : parts) total.add(value);
    if (s == 0) reference = total;  // offsets[0] is the estimate itself
    values.push_back(total.objective(cost.options()));
    const std::vector<double> share = frame_shares(parts, reference, cost.options());
    for (std::size_t p = 0; p < share.size(); ++p) {
      const std::size_t unit = sweep[p / static_cast<std::size_t>(sectors)] * static_cast<std::size_t>(sectors) + p % static_cast<std::size_t>(sectors);
      shares(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(unit)) += share[p];
    }
  }
  Uncertainty out = fit_uncertainty(parameters, offsets, values, thresholds, shares);
  out.sweeps = static_cast<int>(sweeps);
  return out;
}

}  // namespace liraco
