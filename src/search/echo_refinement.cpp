#include "liraco/search/echo_refinement.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "liraco/search/model_spread.hpp"

namespace liraco {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct EchoProblem {
  const EchoCorrelation* echo;
  const MountRotation* mount;
  Xi base;
  std::vector<int> parameters;
  int evaluations = 0;
  double best = -kInfinity;
  Xi best_xi{};

  Xi xi_of(const std::vector<double>& x) const {
    Xi xi = base;
    for (std::size_t k = 0; k < parameters.size(); ++k) xi[static_cast<std::size_t>(parameters[k])] = x[k];
    return xi;
  }
  double value(const Xi& xi) {
    ++evaluations;
    const double v = echo->evaluate(T_from_xi(xi, *mount));
    if (v > best) {
      best = v;
      best_xi = xi;
    }
    return v;
  }
};

double negative_echo(const std::vector<double>& x, std::vector<double>&, void* data) {
  EchoProblem& problem = *static_cast<EchoProblem*>(data);
  return -problem.value(problem.xi_of(x));
}

// BOBYQA from `start` within the bounds around it; the best point seen.
Xi maximise(const EchoCorrelation& echo, const MountRotation& mount, const Xi& start,
            const std::vector<int>& parameters, const EchoRefinementOptions& options, double& objective,
            int& evaluations) {
  EchoProblem problem{&echo, &mount, start, parameters};
  problem.value(start);
  std::vector<double> x, lower, upper, step, xtol;
  for (int p : parameters) {
    const bool angle = xi_param_is_angle(p);
    const double bound = angle ? options.bound_deg : options.bound_m;
    x.push_back(start[static_cast<std::size_t>(p)]);
    lower.push_back(x.back() - bound);
    upper.push_back(x.back() + bound);
    step.push_back(angle ? options.step_deg : options.step_m);
    xtol.push_back(angle ? 1e-3 : 1e-4);
  }
  nlopt::opt optimiser(nlopt::LN_BOBYQA, static_cast<unsigned>(parameters.size()));
  optimiser.set_lower_bounds(lower);
  optimiser.set_upper_bounds(upper);
  optimiser.set_initial_step(step);
  optimiser.set_xtol_abs(xtol);
  optimiser.set_maxeval(options.max_evaluations);
  optimiser.set_min_objective(negative_echo, &problem);
  double minimum = 0.0;
  try {
    optimiser.optimize(x, minimum);
  } catch (const std::exception&) {
    // roundoff or a forced stop: the best point seen stands
  }
  objective = problem.best;
  evaluations += problem.evaluations;
  return problem.best_xi;
}

// The central composite design around xi at the refinement's steps, fitted with the sectors'
// shares as the resampled units.
Uncertainty echo_uncertainty(const EchoCorrelation& echo, const MountRotation& mount, const Xi& xi,
                             const std::vector<int>& parameters, const EchoRefinementOptions& options,
                             int& evaluations) {
  const int n = static_cast<int>(parameters.size());
  std::vector<double> steps;
  for (int p : parameters) steps.push_back(xi_param_is_angle(p) ? options.step_deg : options.step_m);
  const std::vector<Eigen::VectorXd> offsets = central_composite_design(steps);
  std::vector<double> values;
  Eigen::MatrixXd shares(static_cast<Eigen::Index>(offsets.size()), echo.options().sectors);
  const EchoSums reference = echo.sums(T_from_xi(xi, mount));
  for (std::size_t s = 0; s < offsets.size(); ++s) {
    Xi at = xi;
    for (int i = 0; i < n; ++i)
      at[static_cast<std::size_t>(parameters[static_cast<std::size_t>(i)])] += offsets[s](i);
    const EchoSums sums = echo.sums(T_from_xi(at, mount));
    const std::vector<double> sector = sums.linearised_shares(reference);
    for (std::size_t c = 0; c < sector.size(); ++c)
      shares(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(c)) = sector[c];
    values.push_back(sums.objective());
    ++evaluations;
  }
  return fit_uncertainty(parameters, offsets, values, ConstraintThresholds{}, shares);
}

std::vector<EchoBeam> beam_variants(const EchoBeam& beam) {
  EchoBeam narrow = beam, wide = beam, flat = beam;
  narrow.fwhm_deg = beam.fwhm_deg * 0.78;
  wide.fwhm_deg = beam.fwhm_deg * 1.33;
  flat.flat = !beam.flat;
  return {narrow, wide, flat};
}

}  // namespace

void EchoRefinementOptions::validate() const {
  if (!(bound_deg > 0.0 && bound_deg <= 20.0 && bound_m > 0.0 && bound_m <= 5.0))
    throw std::invalid_argument("echo refinement bounds must be within 20 deg / 5 m");
  if (!(step_deg > 0.0 && step_deg <= bound_deg && step_m > 0.0 && step_m <= bound_m))
    throw std::invalid_argument("echo refinement steps must be positive and within the bounds");
  if (max_evaluations < 10) throw std::invalid_argument("echo refinement needs at least 10 evaluations");
}

std::vector<int> echo_parameters(const std::array<bool, 6>& locked) {
  std::vector<int> parameters;
  for (int p : {0, 1, 5})
    if (!locked[static_cast<std::size_t>(p)]) parameters.push_back(p);
  return parameters;
}

EchoRefinement refine_heights(const EchoCorrelation& echo, const MountRotation& mount, const Xi& xi,
                              const std::array<bool, 6>& locked, double tilt_sigma_deg,
                              const std::array<double, 6>& extra_sigma,
                              const EchoRefinementOptions& options) {
  options.validate();
  check_antenna_tilt_sigma(tilt_sigma_deg);
  EchoRefinement out;
  out.parameters = echo_parameters(locked);
  out.start_xi = out.xi = xi;
  out.extra_sigma = extra_sigma;
  out.frames = echo.frames();
  out.points = echo.point_count();
  out.echo = echo.options();
  out.start_objective = out.objective = echo.evaluate(T_from_xi(xi, mount));
  ++out.evaluations;
  if (out.parameters.empty() || echo.frames() == 0) return out;
  out.xi = maximise(echo, mount, xi, out.parameters, options, out.objective, out.evaluations);
  out.uncertainty = echo_uncertainty(echo, mount, out.xi, out.parameters, options, out.evaluations);
  const auto fit_variant = [&](const EchoBeam& beam, std::array<double, 6>& largest_move) {
    EchoVariantFit fit{beam, {}, 0.0};
    fit.xi = maximise(echo.with_beam(beam), mount, out.xi, out.parameters, options, fit.objective,
                      out.evaluations);
    for (int p : out.parameters) {
      const std::size_t k = static_cast<std::size_t>(p);
      largest_move[k] = std::max(largest_move[k], std::abs(fit.xi[k] - out.xi[k]));
    }
    out.variants.push_back(fit);
  };
  for (const EchoBeam& beam : beam_variants(echo.options().beam)) fit_variant(beam, out.model_sigma);
  if (tilt_sigma_deg > 0.0)
    for (double sign : {1.0, -1.0}) {
      EchoBeam tilted = echo.options().beam;
      tilted.tilt_deg += sign * tilt_sigma_deg;
      fit_variant(tilted, out.tilt_sigma);
    }
  for (std::size_t i = 0; i < out.parameters.size(); ++i) {
    const std::size_t k = static_cast<std::size_t>(out.parameters[i]);
    const double resampling = out.resampling_sigma[k] =
        out.uncertainty.data_sigma.empty() ? out.uncertainty.sigma[i] : out.uncertainty.data_sigma[i];
    out.sigma[k] = std::isfinite(resampling)
                       ? std::sqrt(resampling * resampling + out.model_sigma[k] * out.model_sigma[k] +
                                   out.tilt_sigma[k] * out.tilt_sigma[k] + extra_sigma[k] * extra_sigma[k])
                       : kInfinity;
  }
  return out;
}

}  // namespace liraco
