#pragma once
// Robustness trials (the paper's experiment): N seeded random initial guesses around a
// reference xi, each calibrated exactly as `liraco calibrate` would from it (calibrate_cost:
// multi-start, profile intervals, a better profile point adopted); every start, end, cost,
// seed and evaluation count is kept.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "liraco/cost/echo_correlation.hpp"
#include "liraco/io/task_checkpoint.hpp"
#include "liraco/search/branch_and_bound.hpp"
#include "liraco/search/calibration.hpp"
#include "liraco/search/model_spread.hpp"
#include "liraco/search/prior.hpp"
#include "liraco/util/task_farm.hpp"

namespace liraco {

struct TrialsOptions {
  int trials = 100;
  double spread_deg = 5.0;  // initial guesses uniform within reference +- these
  double spread_m = 1.0;
  std::uint64_t seed = 1;
  CalibrationOptions calibration;  // its random starts take seeds derived from `seed`
  bool profile = true;             // profile intervals in each trial's reported sigma
  // The dataset's alternative sensor models (model_variants_of) for the model spread in each
  // trial's sigma, as calibrate has it; null: none. The noise experiment never uses them (its
  // clouds are moved, the variants' are not).
  const ModelVariants* model_variants = nullptr;
  // The height refinement as calibrate has it (echo_objective_of the dataset); null: none.
  const EchoCorrelation* echo_objective = nullptr;
  GaussianPrior prior;  // given: each trial's end is the MAP with it, as calibrate --prior
  double antenna_tilt_sigma_deg = kAntennaTiltSigmaDeg;
  std::optional<CertifyOptions> certify;  // given: each trial is certified, as calibrate --certify
  // Success: |error| within these, per parameter (yaw 0.1 deg, roll/pitch 0.3 deg, x/y 3 cm, z 5 cm).
  std::array<double, 6> success_tolerance{0.3, 0.3, 0.1, 0.03, 0.03, 0.05};
};

struct TrialsResult {
  std::vector<Xi> starts, ends, truths;  // truths: the reference, or the moved truth (noise)
  std::vector<double> objective_start, objective_end;
  std::vector<int> evaluations;
  std::vector<std::uint64_t> seeds;  // of each trial's random starts (trial_seed)
  std::vector<Xi> reported_sigma;  // what calibrate would report per trial (reported_uncertainty.hpp); 0: locked
  // The main search's own estimate and sigma per trial, before the height refinement (and a
  // prior) replaced roll, pitch and t_z: the same as ends / reported_sigma where neither ran.
  std::vector<Xi> search_ends, search_sigma;
  std::vector<bool> success;  // against the reference, free parameters only
  // With certify: per trial the certified gap, the search's own gap to the upper bound, the
  // certified best, and whether the branch-and-bound's better point became the end.
  std::vector<double> certified_gap, search_gap, search_shortfall, certified_best;
  std::vector<bool> certified_adopted;
  std::vector<bool> search_within_gap;  // the search's end was within the target gap of the certified best
  int searches_within_gap() const;      // trials whose search was already at the certified optimum
  std::array<double, 6> mean_error{}, std_error{};
  std::array<double, 6> median_reported_sigma{};
  // Root mean square of the finite reported sigmas (the sigma whose square is their mean
  // variance: what compares with std_error) and how many trials have |error - mean_error| within
  // twice their own sigma (95% of them if the sigmas describe a Gaussian spread).
  std::array<double, 6> rms_reported_sigma{};
  std::array<int, 6> within_two_sigma{};
  std::array<int, 6> truth_within_two_sigma{};  // |error| within twice the trial's sigma: bias counts
  std::array<double, 6> rms_error{};
  int successes() const;
};

// Where finished trials are recorded so a killed run resumes (on the root; null: nowhere), and
// which of the checkpoint's sections holds this run's (a study's world, a threshold pair).
struct TrialsResume {
  TaskCheckpoint* checkpoint = nullptr;
  std::size_t section = 0;
};

// The seed of trial `trial`'s random starts: `liraco calibrate --seed` with it reproduces the trial.
std::uint64_t trial_seed(std::uint64_t seed, int trial);

// The trials are the farm's tasks; on several processes only the root's result is filled (the
// same as one process's), the others' is empty. Trials found in the checkpoint are not run again.
TrialsResult run_trials(const CostFunction& cost, const MountRotation& mount, const Xi& reference,
                        const TrialsOptions& options, const std::function<void(int, int)>& progress = {},
                        const TaskFarm& farm = serial_task_farm(), const TrialsResume& resume = {});

// The random-noise experiment: each trial moves the LiDAR cloud by a seeded random transform N
// (within the spreads), so the true extrinsic becomes T_reference * inv(N); calibration starts
// from the reference and its error is taken against the moved truth.
TrialsResult run_noise_trials(const CostFunction& cost, const MountRotation& mount, const Xi& reference,
                              const TrialsOptions& options, const std::function<void(int, int)>& progress = {},
                              const TaskFarm& farm = serial_task_farm(), const TrialsResume& resume = {});

// Success flags, mean and std of end - truth (shared by both experiments).
void summarise_trials(TrialsResult& result, const TrialsOptions& options);

}  // namespace liraco
