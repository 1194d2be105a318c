#include "work_budget.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "processes.hpp"

namespace liraco::app {
namespace {

std::string duration_text(double seconds) {
  std::ostringstream out;
  out.precision(2);
  if (seconds < 120.0) out << std::fixed << seconds << " s";
  else if (seconds < 7200.0) out << std::fixed << seconds / 60.0 << " min";
  else if (seconds < 2.0 * 86400.0) out << std::fixed << seconds / 3600.0 << " h";
  else out << std::scientific << seconds / 86400.0 << " days";
  return out.str();
}

}  // namespace

void WorkBudget::add_to(CLI::App& command) {
  command.add_flag("--force", force, "run even when the work is beyond the limits said (1e7 evaluations or 12 h)");
}

void announce_work(const std::string& what, double evaluations, double seconds_per_evaluation, const WorkBudget& budget) {
  std::ostringstream line;
  line << what << ": " << std::defaultfloat << std::setprecision(4) << evaluations << " evaluations";
  const int processes = process_count();
  const double seconds = seconds_per_evaluation >= 0.0 ? evaluations * seconds_per_evaluation / processes : -1.0;
  if (seconds >= 0.0) line << ", about " << duration_text(seconds) << " at " << seconds_per_evaluation * 1e3 << " ms each";
  if (processes > 1) line << " on " << processes << " processes";
  std::cout << line.str() << '\n' << std::flush;
  // The root decides alone (the ranks' timings differ); its refusal ends them all.
  if (budget.force || !is_root_process()) return;
  if (evaluations > kUnforcedEvaluations || seconds > kUnforcedSeconds)
    throw std::invalid_argument(line.str() + ": beyond 1e7 evaluations or 12 h; give --force to run it anyway");
}

double seconds_per_call(const std::function<void()>& call) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const auto start = std::chrono::steady_clock::now();
    call();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

}  // namespace liraco::app
