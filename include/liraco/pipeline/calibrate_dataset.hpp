#pragma once
// The calibration liraco ships, as one library call: what `liraco calibrate` prints and writes,
// what every `liraco trials` trial is, and what the Python module's calibrate() returns.
//
//   search        multi-start NLopt refinement from the guess, or the multi-resolution global search
//   offsets       optionally the radar range offset and the LiDAR time offset, each on a grid with
//                 the extrinsic refined at every value, then the multi-start again at the chosen ones
//   uncertainty   the curvature at the estimate, the profile intervals (a better point found on a
//                 profile is adopted as the estimate), and the sigma reported from all of them
#include <functional>
#include <optional>
#include <string>

#include "liraco/pipeline/engine_settings.hpp"
#include "liraco/search/calibration.hpp"
#include "liraco/search/global_search.hpp"
#include "liraco/search/profile_uncertainty.hpp"
#include "liraco/search/reported_uncertainty.hpp"
#include "liraco/search/secondary_search.hpp"
#include "liraco/search/uncertainty.hpp"

namespace liraco {

struct PipelineSettings {
  CalibrationOptions calibration;  // the multi-start; its bounds and locks apply to every step
  bool global = false;             // the global search instead of the multi-start
  GlobalSearchOptions global_options;  // its grid and pyramid; bounds, locks and refinement from `calibration`
  bool profile = true;                 // the profile intervals (slower; without them sigma misses ridges)
  std::string range_offset_grid;       // "RANGE_M:STEP_M" around the dataset's offset; empty: not estimated
  std::string time_offset_grid;        // "RANGE_MS:STEP_MS" around the engine's; empty: not estimated
  std::function<void(std::size_t done, std::size_t total)> progress;  // the global search's steps
  void validate() const;  // throws std::invalid_argument naming the setting
};

struct CalibrationReport {
  CalibrationResult result;  // result.xi is the estimate; result.starts every start (or global optimum)
  Uncertainty uncertainty;   // the curvature at the estimate
  std::optional<ProfileResult> profile;
  ReportedUncertainty reported;
  bool profile_point_adopted = false;  // a profile step beat the search's optimum and became the estimate
  std::optional<GlobalSearchResult> global;
  std::optional<SecondaryCurve> range_offset_m, time_offset_ms;
  double seconds = 0.0;
};

// The search and the uncertainty on a prepared cost (no offsets: they need the dataset).
CalibrationReport calibrate_cost(const CostFunction& cost, const MountRotation& mount, const Xi& initial,
                                 const PipelineSettings& settings);

struct DatasetCalibration {
  CalibrationReport report;
  CostFunction cost;      // the final cost (at the estimated offsets)
  EngineSettings engine;  // as used: motion compensation decided, the estimated time offset
};

// Everything: builds the cost, searches, estimates the offsets asked for, reports.
DatasetCalibration calibrate_dataset(const Dataset& dataset, const EngineSettings& engine, const MountRotation& mount,
                                     const Xi& initial, const PipelineSettings& settings);

// The same dataset with every sweep's radar range offset replaced.
Dataset with_range_offset(const Dataset& dataset, double offset_m);

}  // namespace liraco
