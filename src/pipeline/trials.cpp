#include "liraco/pipeline/trials.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>

#include <Eigen/Geometry>

#include "liraco/pipeline/calibrate_dataset.hpp"
#include "liraco/util/seeded_random.hpp"

namespace liraco {

namespace {

// One trial as a task's result: start, truth, end, the two objectives, evaluations, seed (its
// bits), reported sigma, whether certified and the certificate's six figures, then the main
// search's own estimate and sigma.
constexpr std::size_t kTrialValues = 47;

// The main search's estimate and sigma, before the height refinement and the prior replaced any.
std::pair<Xi, Xi> search_estimate(const CalibrationReport& report) {
  if (report.heights && report.band_reported) return {report.heights->start_xi, report.band_reported->sigma};
  if (report.prior) return {report.prior->data_xi, report.prior->data_sigma};
  return {report.result.xi, report.reported.sigma};
}

// Calibrates one trial exactly as `liraco calibrate` would from its guess (its own seed for the
// random starts).
std::vector<double> run_one(const CostFunction& cost, const MountRotation& mount, const Xi& start, const Xi& truth,
                            int trial, const TrialsOptions& options, const ModelVariants* variants) {
  PipelineSettings settings;
  settings.calibration = options.calibration;
  settings.calibration.seed = trial_seed(options.seed, trial);
  settings.profile = options.profile;
  settings.prior = options.prior;
  settings.antenna_tilt_sigma_deg = options.antenna_tilt_sigma_deg;
  settings.certify = options.certify;
  settings.refine_heights = options.echo_objective != nullptr;
  settings.echo_objective = options.echo_objective;
  const CalibrationReport report = calibrate_cost(cost, mount, start, settings, variants);
  std::vector<double> packed;
  for (const Xi* xi : {&start, &truth, &report.result.xi}) packed.insert(packed.end(), xi->begin(), xi->end());
  packed.push_back(report.result.objective_initial);
  packed.push_back(report.result.objective);
  packed.push_back(report.result.evaluations);
  packed.push_back(std::bit_cast<double>(settings.calibration.seed));
  packed.insert(packed.end(), report.reported.sigma.begin(), report.reported.sigma.end());
  const auto& c = report.certified;
  packed.push_back(c ? 1.0 : 0.0);
  for (double value : {c ? c->certificate.gap : 0.0, c ? c->search_gap : 0.0, c ? c->search_shortfall : 0.0,
                       c ? c->certificate.best : 0.0, c && c->adopted ? 1.0 : 0.0, c && c->search_within_gap ? 1.0 : 0.0})
    packed.push_back(value);
  const auto [search_xi, search_sigma] = search_estimate(report);
  for (const Xi* xi : {&search_xi, &search_sigma}) packed.insert(packed.end(), xi->begin(), xi->end());
  return packed;
}

Xi xi_at(const std::vector<double>& packed, std::size_t at) {
  Xi xi;
  std::copy(packed.begin() + static_cast<std::ptrdiff_t>(at), packed.begin() + static_cast<std::ptrdiff_t>(at + 6), xi.begin());
  return xi;
}

void append_trial(TrialsResult& result, const std::vector<double>& packed) {
  if (packed.size() != kTrialValues) throw std::runtime_error("a trial came back with the wrong length");
  result.starts.push_back(xi_at(packed, 0));
  result.truths.push_back(xi_at(packed, 6));
  result.ends.push_back(xi_at(packed, 12));
  result.objective_start.push_back(packed[18]);
  result.objective_end.push_back(packed[19]);
  result.evaluations.push_back(static_cast<int>(packed[20]));
  result.seeds.push_back(std::bit_cast<std::uint64_t>(packed[21]));
  result.reported_sigma.push_back(xi_at(packed, 22));
  result.search_ends.push_back(xi_at(packed, 35));
  result.search_sigma.push_back(xi_at(packed, 41));
  if (packed[28] == 0.0) return;
  result.certified_gap.push_back(packed[29]);
  result.search_gap.push_back(packed[30]);
  result.search_shortfall.push_back(packed[31]);
  result.certified_best.push_back(packed[32]);
  result.certified_adopted.push_back(packed[33] != 0.0);
  result.search_within_gap.push_back(packed[34] != 0.0);
}

// Every trial on the farm but those the checkpoint holds; the root records each as it comes
// back, assembles them in trial order and summarises.
TrialsResult farm_trials(int trials, const TaskBody& body, const TrialsOptions& options, const TaskFarm& farm,
                         const std::function<void(int, int)>& progress, const TrialsResume& resume) {
  std::vector<std::vector<double>> packed(static_cast<std::size_t>(trials));
  if (farm.is_root() && resume.checkpoint)
    for (auto& [trial, values] : resume.checkpoint->resumed(resume.section))
      if (trial < packed.size() && values.size() == kTrialValues) packed[trial] = std::move(values);
  std::vector<std::size_t> tasks;
  for (std::size_t t = 0; t < packed.size(); ++t)
    if (packed[t].empty()) tasks.push_back(t);
  int done = trials - static_cast<int>(tasks.size());
  if (progress && done > 0) progress(done, trials);
  farm.run(tasks, body, [&](std::size_t trial, std::vector<double>&& values) {
    if (resume.checkpoint) resume.checkpoint->append(resume.section, trial, values);
    packed.at(trial) = std::move(values);
    if (progress) progress(++done, trials);
  });
  TrialsResult result;
  if (!farm.is_root()) return result;
  for (const std::vector<double>& trial : packed) append_trial(result, trial);
  summarise_trials(result, options);
  return result;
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
                        const TrialsOptions& options, const std::function<void(int, int)>& progress,
                        const TaskFarm& farm, const TrialsResume& resume) {
  SeededRandom random(options.seed);
  std::vector<Xi> starts;
  for (int trial = 0; trial < options.trials; ++trial) {
    const Xi offset = random_offset(random, options.spread_deg, options.spread_m, options.calibration.locked);
    Xi start = reference;
    for (int k = 0; k < 6; ++k) start[k] += offset[k];
    starts.push_back(start);
  }
  const TaskBody trial = [&](std::size_t t) {
    return run_one(cost, mount, starts[t], reference, static_cast<int>(t), options, options.model_variants);
  };
  return farm_trials(options.trials, trial, options, farm, progress, resume);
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
                              const TrialsOptions& options, const std::function<void(int, int)>& progress,
                              const TaskFarm& farm, const TrialsResume& resume) {
  SeededRandom random(options.seed);
  const Eigen::Isometry3d T_reference = T_from_xi(reference, mount);
  std::vector<Xi> noises;
  for (int trial = 0; trial < options.trials; ++trial)
    noises.push_back(random_offset(random, options.spread_deg, options.spread_m, options.calibration.locked));
  const TaskBody trial = [&](std::size_t t) {
    const Eigen::Isometry3d N = T_from_xi(noises[t], mount_from_name("identity"));
    std::vector<PreparedFrame> moved = cost.frames();
    for (PreparedFrame& frame : moved)
      for (std::size_t i = 0; i < frame.size(); ++i) {
        const Eigen::Vector3d p = N * Eigen::Vector3d(frame.x_m[i], frame.y_m[i], frame.z_m[i]);
        frame.x_m[i] = static_cast<float>(p.x());
        frame.y_m[i] = static_cast<float>(p.y());
        frame.z_m[i] = static_cast<float>(p.z());
      }
    const CostFunction moved_cost(std::move(moved), cost.options());
    return run_one(moved_cost, mount, reference, xi_from_T(T_reference * N.inverse(), mount), static_cast<int>(t), options,
                   nullptr);
  };
  return farm_trials(options.trials, trial, options, farm, progress, resume);
}

}  // namespace liraco
