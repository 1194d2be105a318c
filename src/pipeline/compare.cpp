#include "liraco/pipeline/compare.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "liraco/pipeline/trials.hpp"
#include "liraco/search/calibration.hpp"
#include "liraco/util/seeded_random.hpp"

namespace liraco {
namespace {

void summarise(MethodTrials& m) {
  const double n = static_cast<double>(m.ends.size());
  for (int k = 0; k < 6; ++k) {
    double sum = 0.0, sum_sq = 0.0;
    for (const Xi& xi : m.ends) sum += xi[k];
    m.mean[k] = sum / n;
    for (const Xi& xi : m.ends) sum_sq += (xi[k] - m.mean[k]) * (xi[k] - m.mean[k]);
    m.std[k] = m.ends.size() > 1 ? std::sqrt(sum_sq / (n - 1.0)) : 0.0;
  }
  double seconds = 0.0;
  for (double s : m.seconds) seconds += s;
  m.mean_seconds = seconds / n;
}

// liraco estimates what it does not lock; a baseline what it can.
std::array<bool, 6> estimated_by(const std::string& method, const std::array<bool, 6>& locked) {
  if (method != "liraco") return baseline_estimates(baseline_method_from_name(method));
  std::array<bool, 6> free{};
  for (int k = 0; k < 6; ++k) free[k] = !locked[k];
  return free;
}

}  // namespace

void check_compare_methods(const std::vector<std::string>& methods) {
  if (methods.empty())
    throw std::invalid_argument("compare: name at least one of liraco, icp, icp-plane, tm, fmt");
  for (const std::string& method : methods)
    if (method != "liraco") baseline_method_from_name(method);  // throws naming it
}

CompareResult run_compare(const Dataset& dataset, const EngineSettings& engine, const MountRotation& mount,
                          const Xi& reference, const CompareOptions& options,
                          const std::function<void(int, int)>& progress) {
  if (options.trials < 1) throw std::invalid_argument("compare: --trials must be at least 1");
  check_compare_methods(options.methods);
  CompareResult result;
  result.reference = reference;
  SeededRandom random(options.seed);
  for (int trial = 0; trial < options.trials; ++trial) {
    const Xi offset =
        random_offset(random, options.spread_deg, options.spread_m, options.liraco.calibration.locked);
    Xi start = reference;
    for (int k = 0; k < 6; ++k) start[k] += offset[k];
    result.starts.push_back(start);
  }
  std::optional<CostFunction> cost;
  EngineSettings settings = engine;
  BaselineOptions baseline = options.baseline;
  baseline.v_threshold = engine.prepare.occupancy.v_threshold;
  baseline.min_range_m = engine.prepare.occupancy.min_range_m.value_or(dataset.radar_min_range_m);
  const int total = options.trials * static_cast<int>(options.methods.size());
  int done = 0;
  for (const std::string& method : options.methods) {
    MethodTrials trials;
    trials.method = method;
    trials.estimated = estimated_by(method, options.liraco.calibration.locked);
    for (int trial = 0; trial < options.trials; ++trial) {
      const Xi& start = result.starts[static_cast<std::size_t>(trial)];
      const auto started = std::chrono::steady_clock::now();
      if (method == "liraco") {
        if (!cost) cost.emplace(build_cost_function(dataset, settings));  // once; its time is not a trial's
        PipelineSettings pipeline = options.liraco;
        pipeline.calibration.seed =
            trial_seed(options.seed, trial);  // as trials: calibrate --seed reproduces it
        trials.ends.push_back(calibrate_cost(*cost, mount, start, pipeline).result.xi);
      } else {
        trials.ends.push_back(
            run_baseline(baseline_method_from_name(method), dataset.frames, mount, start, baseline).xi);
      }
      trials.seconds.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
      if (progress) progress(++done, total);
    }
    summarise(trials);
    result.methods.push_back(std::move(trials));
  }
  return result;
}

std::string compare_table_markdown(const CompareResult& result, const std::string& reference_label) {
  std::ostringstream out;
  out << std::fixed;
  out << "| method |";
  for (const char* name : kXiNames) out << ' ' << name << " |";
  out << " s / calibration |\n|---|";
  for (int k = 0; k < 6; ++k) out << "---|";
  out << "---|\n| " << reference_label << " |";
  for (int k = 0; k < 6; ++k)
    out << ' ' << std::setprecision(xi_param_is_angle(k) ? 3 : 4) << result.reference[k] << " |";
  out << " |\n";
  std::array<int, 6> best{};
  for (int k = 0; k < 6; ++k) {
    best[k] = -1;
    double closest = INFINITY;
    for (std::size_t m = 0; m < result.methods.size(); ++m) {
      const double gap = std::abs(result.methods[m].mean[k] - result.reference[k]);
      if (result.methods[m].estimated[k] && gap < closest) {
        closest = gap;
        best[k] = static_cast<int>(m);
      }
    }
  }
  for (std::size_t m = 0; m < result.methods.size(); ++m) {
    const MethodTrials& method = result.methods[m];
    out << "| " << method.method << " |";
    for (int k = 0; k < 6; ++k) {
      if (!method.estimated[k]) {
        out << " - |";
        continue;
      }
      std::ostringstream cell;
      cell << std::fixed << std::setprecision(xi_param_is_angle(k) ? 3 : 4) << method.mean[k] << " ("
           << method.std[k] << ")";
      out << ' ' << (best[k] == static_cast<int>(m) ? "**" + cell.str() + "**" : cell.str()) << " |";
    }
    out << ' ' << std::setprecision(2) << method.mean_seconds << " |\n";
  }
  return out.str();
}

}  // namespace liraco
