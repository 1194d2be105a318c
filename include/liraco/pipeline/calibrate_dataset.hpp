#pragma once
// The calibration liraco ships, as one library call: what `liraco calibrate` prints and writes,
// what every `liraco trials` trial is, and what the Python module's calibrate() returns.
//
//   search        multi-start NLopt refinement from the guess, or the multi-resolution global search
//   offsets       optionally the radar range offset and the LiDAR time offset, each on a grid with
//                 the extrinsic refined at every value, then the multi-start again at the chosen ones
//   uncertainty   the curvature and the resampling over sweeps at the estimate, the profile
//                 intervals (a better point found on a profile is adopted as the estimate), the
//                 optima of alternative sensor models (model_variants.hpp), and the sigma reported
//                 from them (reported_uncertainty.hpp)
//   certify       optionally phi's branch-and-bound over the search box, seeded with the search's
//                 optimum: a better point it finds becomes the estimate (before the uncertainty)
//   heights       roll, pitch and t_z refined on the echo objective (echo_refinement.hpp) from the
//                 estimate, yaw and t_x / t_y held; their sigma becomes the refinement's
//   prior         optionally a Gaussian prior: the estimate becomes the MAP and sigma its posterior
#include <functional>
#include <optional>
#include <string>

#include "liraco/cost/echo_correlation.hpp"
#include "liraco/pipeline/engine_settings.hpp"
#include "liraco/pipeline/time_offset_observability.hpp"
#include "liraco/search/branch_and_bound.hpp"
#include "liraco/search/calibration.hpp"
#include "liraco/search/echo_refinement.hpp"
#include "liraco/search/global_search.hpp"
#include "liraco/search/model_spread.hpp"
#include "liraco/search/prior.hpp"
#include "liraco/search/profile_uncertainty.hpp"
#include "liraco/search/reported_uncertainty.hpp"
#include "liraco/search/secondary_search.hpp"
#include "liraco/search/uncertainty.hpp"

namespace liraco {

struct PipelineSettings {
  CalibrationOptions calibration;  // the multi-start; its bounds and locks apply to every step
  bool global = false;             // the global search instead of the multi-start
  GlobalSearchOptions global_options;  // its grid and pyramid; bounds, locks and refinement from `calibration`
  // Where the global search, the profile intervals and the model variants' fits run (null:
  // here); every process ends with the same report, the one a single process makes.
  const TaskFarm* farm = nullptr;
  bool profile = true;                 // the profile intervals (a better point on them is adopted)
  bool model_spread = true;            // the alternative sensor models' optima in sigma
  double antenna_tilt_sigma_deg = kAntennaTiltSigmaDeg;  // the radar antenna's unknown tilt (model_spread.hpp)
  GaussianPrior prior;                 // given: the estimate is the MAP with it (prior.hpp)
  std::string range_offset_grid;       // "RANGE_M:STEP_M" around the dataset's offset; empty: not estimated
  std::string time_offset_grid;        // "RANGE_MS:STEP_MS" around the engine's; empty: not estimated
  std::optional<CertifyOptions> certify;  // given: certify the optimum over the search box (phi only)
  // The height refinement: on (calibrate_dataset builds the echo objective from the dataset;
  // calibrate_cost needs `echo_objective`), its objective's beam and its optimiser.
  bool refine_heights = true;
  EchoOptions echo;
  EchoRefinementOptions echo_refinement;
  const EchoCorrelation* echo_objective = nullptr;  // calibrate_cost's; calibrate_dataset builds its own
  std::function<void(std::size_t done, std::size_t total)> progress;  // the global search's steps
  std::function<void(const GapStep&)> certify_progress;               // the branch-and-bound's steps
  std::function<void(const std::string& stage)> stage;                // each stage as it starts
  void validate() const;  // throws std::invalid_argument naming the setting
  // Also what needs the engine: --certify with an objective it cannot bound.
  void validate_with(const EngineSettings& engine) const;
};

// The certificate of the search's optimum and what became of it.
struct CertifiedEstimate {
  Certificate certificate;
  double search_objective = 0.0;  // the search's optimum before the branch-and-bound
  double search_gap = 0.0;         // (upper bound - search's optimum) / best: its own certificate
  double search_shortfall = 0.0;   // (best - search's optimum) / best: how much better the best found is
  bool search_within_gap = false;  // search_shortfall <= the target: the search was at the optimum
  bool adopted = false;            // the branch-and-bound found a better point: now the estimate
};

struct CalibrationReport {
  CalibrationResult result;  // result.xi is the estimate; result.starts every start (or global optimum)
  Uncertainty uncertainty;   // the curvature at the estimate
  std::optional<ProfileResult> profile;
  std::optional<ModelSpread> model_spread;
  std::optional<PriorFusion> prior;  // the data's own estimate and sigma are in it
  ReportedUncertainty reported;
  bool profile_point_adopted = false;  // a profile step beat the search's optimum and became the estimate
  std::optional<GlobalSearchResult> global;
  std::optional<CertifiedEstimate> certified;
  // The height refinement, when it ran; the main search's own estimate and sigma are in it
  // (start_xi) and in band_reported.
  std::optional<EchoRefinement> heights;
  std::optional<ReportedUncertainty> band_reported;
  std::string heights_skipped;  // why it did not run, when asked for
  std::optional<SecondaryCurve> range_offset_m, time_offset_ms;
  std::optional<TimeOffsetObservability> time_offset_observability;  // when the time offset was asked for
  double seconds = 0.0;
};

// The correlation of the estimate's six parameters, which a prior's fusion uses (identity where
// no resampling was formed): the main search's resampling covariance, but for the parameters the
// height refinement replaced, correlated as its own resampling says among themselves and not at
// all with the ones it held.
Eigen::MatrixXd estimate_correlation(const CalibrationReport& report);

// The search and the uncertainty on a prepared cost (no offsets: they need the dataset).
// `variants` (may be null: no model spread) as model_variants_of(dataset, engine) gives them.
CalibrationReport calibrate_cost(const CostFunction& cost, const MountRotation& mount, const Xi& initial,
                                 const PipelineSettings& settings, const ModelVariants* variants = nullptr);

struct DatasetCalibration {
  CalibrationReport report;
  CostFunction cost;      // the final cost (at the estimated offsets)
  EngineSettings engine;  // as used: motion compensation decided, the estimated time offset
};

// Everything: builds the cost, searches, estimates the offsets asked for, reports.
DatasetCalibration calibrate_dataset(const Dataset& dataset, const EngineSettings& engine, const MountRotation& mount,
                                     const Xi& initial, const PipelineSettings& settings);

// The echo objective of the dataset for the height refinement, as calibrate_dataset builds it
// (the engine's LiDAR preprocessing and threads): none when roll, pitch and t_z are all locked.
// trials and study hand it to each trial (TrialsOptions::echo_objective).
std::optional<EchoCorrelation> echo_objective_of(const Dataset& dataset, const EngineSettings& engine,
                                                 const std::array<bool, 6>& locked,
                                                 const EchoOptions& echo = {});

// The same dataset with every sweep's radar range offset replaced.
Dataset with_range_offset(const Dataset& dataset, double offset_m);

}  // namespace liraco
