#pragma once
// The paper's comparison: LiRaCo and the baselines from the same seeded initial guesses on the
// same frames; per method the estimates, what it estimates at all, its time per calibration,
// and the paper's table (mean (std) per parameter, '-' where a method cannot estimate it).
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "liraco/baseline/baseline.hpp"
#include "liraco/pipeline/calibrate_dataset.hpp"

namespace liraco {

struct CompareOptions {
  std::vector<std::string> methods{"liraco", "icp", "tm", "fmt"};  // liraco, icp, icp-plane, tm, fmt
  int trials = 10;
  double spread_deg = 5.0;  // guesses uniform within reference +- these (the trials' experiment)
  double spread_m = 1.0;
  std::uint64_t seed = 1;
  PipelineSettings
      liraco;  // how liraco calibrates each guess (as calibrate; profile and model spread off by default)
  BaselineOptions baseline;
};

struct MethodTrials {
  std::string method;
  std::array<bool, 6> estimated{};
  std::vector<Xi> ends;
  std::vector<double> seconds;
  std::array<double, 6> mean{}, std{};  // of the estimates
  double mean_seconds = 0.0;
};

struct CompareResult {
  Xi reference{};
  std::vector<Xi> starts;
  std::vector<MethodTrials> methods;
};

// Throws std::invalid_argument naming an unknown method, or for none.
void check_compare_methods(const std::vector<std::string>& methods);

// Throws std::invalid_argument for an unknown method or no trials.
CompareResult run_compare(const Dataset& dataset, const EngineSettings& engine, const MountRotation& mount,
                          const Xi& reference, const CompareOptions& options,
                          const std::function<void(int, int)>& progress = {});

// The paper's table in Markdown: the reference (truth) on top, a row per method with mean (std)
// per parameter, '-' where it does not estimate one, the mean closest to the reference in bold,
// and the seconds per calibration.
std::string compare_table_markdown(const CompareResult& result, const std::string& reference_label);

}  // namespace liraco
