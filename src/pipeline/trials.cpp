#include "liraco/pipeline/trials.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include <Eigen/Geometry>

#include "liraco/pipeline/calibrate_dataset.hpp"
#include "liraco/util/seeded_random.hpp"

namespace liraco {

namespace {

// Calibrates one trial exactly as `liraco calibrate` would from its guess (its own seed for the
// random starts) and records it.
void run_one(const CostFunction& cost, const MountRotation& mount, const Xi& start, const Xi& truth, int trial,
             const TrialsOptions& options, const ModelVariants* variants, TrialsResult& result) {
  PipelineSettings settings;
  settings.calibration = options.calibration;
  settings.calibration.seed = trial_seed(options.seed, trial);
  settings.profile = options.profile;
  settings.prior = options.prior;
  settings.antenna_tilt_sigma_deg = options.antenna_tilt_sigma_deg;
  settings.certify = options.certify;
  const CalibrationReport report = calibrate_cost(cost, mount, start, settings, variants);
  result.starts.push_back(start);
  result.truths.push_back(truth);
  result.ends.push_back(report.result.xi);
  result.objective_start.push_back(report.result.objective_initial);
  result.objective_end.push_back(report.result.objective);
  result.evaluations.push_back(report.result.evaluations);
  result.seeds.push_back(settings.calibration.seed);
  result.reported_sigma.push_back(report.reported.sigma);
  if (report.certified) {
    result.certified_gap.push_back(report.certified->certificate.gap);
    result.search_gap.push_back(report.certified->search_gap);
    result.search_shortfall.push_back(report.certified->search_shortfall);
    result.certified_best.push_back(report.certified->certificate.best);
    result.certified_adopted.push_back(report.certified->adopted);
    result.search_within_gap.push_back(report.certified->search_within_gap);
  }
}

}  // namespace

std::uint64_t trial_seed(std::uint64_t seed, int trial) { return seed * 1000003ULL + static_cast<std::uint64_t>(trial); }

int TrialsResult::searches_within_gap() const {
  int n = 0;
  for (bool within : search_within_gap) n += within ? 1 : 0;
  return n;
}

int TrialsResult::successes() const {
  int n = 0;
  for (bool s : success) n += s ? 1 : 0;
  return n;
}

TrialsResult run_trials(const CostFunction& cost, const MountRotation& mount, const Xi& reference,
                        const TrialsOptions& options, const std::function<void(int, int)>& progress) {
  TrialsResult result;
  SeededRandom random(options.seed);
  for (int trial = 0; trial < options.trials; ++trial) {
    const Xi offset = random_offset(random, options.spread_deg, options.spread_m, options.calibration.locked);
    Xi start = reference;
    for (int k = 0; k < 6; ++k) start[k] += offset[k];
    run_one(cost, mount, start, reference, trial, options, options.model_variants, result);
    if (progress) progress(trial + 1, options.trials);
  }
  summarise_trials(result, options);
  return result;
}

namespace {

void summarise_sigmas(TrialsResult& result, int k) {
  std::vector<double> sigmas;
  double finite_sum2 = 0.0;
  int finite = 0, within = 0, truth_within = 0;
  double error_sum2 = 0.0;
  for (std::size_t t = 0; t < result.reported_sigma.size(); ++t) {
    const double sigma = result.reported_sigma[t][k];
    sigmas.push_back(sigma);
    if (std::isfinite(sigma)) {
      finite_sum2 += sigma * sigma;
      ++finite;
    }
    const double deviation = result.ends[t][k] - result.truths[t][k] - result.mean_error[k];
    if (std::abs(deviation) <= 2.0 * sigma) ++within;
    const double error = result.ends[t][k] - result.truths[t][k];
    if (std::abs(error) <= 2.0 * sigma) ++truth_within;
    error_sum2 += error * error;
  }
  result.within_two_sigma[k] = within;
  result.truth_within_two_sigma[k] = truth_within;
  result.rms_error[k] = result.reported_sigma.empty() ? 0.0 : std::sqrt(error_sum2 / static_cast<double>(result.reported_sigma.size()));
  if (sigmas.empty()) return;
  std::nth_element(sigmas.begin(), sigmas.begin() + sigmas.size() / 2, sigmas.end());
  result.median_reported_sigma[k] = sigmas[sigmas.size() / 2];
  result.rms_reported_sigma[k] = finite > 0 ? std::sqrt(finite_sum2 / finite) : std::numeric_limits<double>::infinity();
}

}  // namespace

void summarise_trials(TrialsResult& result, const TrialsOptions& options) {
  const std::vector<Xi>& truths = result.truths;
  result.success.clear();
  const double n = static_cast<double>(result.ends.size());
  for (std::size_t t = 0; t < result.ends.size(); ++t) {
    bool ok = true;
    for (int k = 0; k < 6; ++k)
      ok = ok && (options.calibration.locked[k] || std::abs(result.ends[t][k] - truths[t][k]) <= options.success_tolerance[k]);
    result.success.push_back(ok);
  }
  for (int k = 0; k < 6 && n > 0; ++k) {
    double sum = 0.0, sum2 = 0.0;
    for (std::size_t t = 0; t < result.ends.size(); ++t) {
      const double e = result.ends[t][k] - truths[t][k];
      sum += e;
      sum2 += e * e;
    }
    result.mean_error[k] = sum / n;
    result.std_error[k] = std::sqrt(std::max(0.0, sum2 / n - result.mean_error[k] * result.mean_error[k]));
    summarise_sigmas(result, k);
  }
}

TrialsResult run_noise_trials(const CostFunction& cost, const MountRotation& mount, const Xi& reference,
                              const TrialsOptions& options, const std::function<void(int, int)>& progress) {
  TrialsResult result;
  SeededRandom random(options.seed);
  const Eigen::Isometry3d T_reference = T_from_xi(reference, mount);
  for (int trial = 0; trial < options.trials; ++trial) {
    const Xi noise_xi = random_offset(random, options.spread_deg, options.spread_m, options.calibration.locked);
    const Eigen::Isometry3d N = T_from_xi(noise_xi, mount_from_name("identity"));
    std::vector<PreparedFrame> moved = cost.frames();
    for (PreparedFrame& frame : moved)
      for (std::size_t i = 0; i < frame.size(); ++i) {
        const Eigen::Vector3d p = N * Eigen::Vector3d(frame.x_m[i], frame.y_m[i], frame.z_m[i]);
        frame.x_m[i] = static_cast<float>(p.x());
        frame.y_m[i] = static_cast<float>(p.y());
        frame.z_m[i] = static_cast<float>(p.z());
      }
    const CostFunction moved_cost(std::move(moved), cost.options());
    run_one(moved_cost, mount, reference, xi_from_T(T_reference * N.inverse(), mount), trial, options, nullptr, result);
    if (progress) progress(trial + 1, options.trials);
  }
  summarise_trials(result, options);
  return result;
}

}  // namespace liraco
