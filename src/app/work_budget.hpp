#pragma once
// How much work a command is about to do, said before it starts; beyond a limit it is refused
// unless --force is given (a mistyped step or count must not run silently for days).
#include <CLI/CLI.hpp>
#include <cstddef>
#include <functional>
#include <string>

namespace liraco::app {

struct WorkBudget {
  bool force = false;
  void add_to(CLI::App& command);
};

// Beyond these a run needs --force: about a day of evaluations on two cores, or more samples
// than a landscape holds in a few GiB.
constexpr double kUnforcedEvaluations = 1e7;
constexpr double kUnforcedSeconds = 12.0 * 3600.0;

// Prints "<what>: N evaluations, about T" to stdout and throws std::invalid_argument when the
// work is beyond the limits above and not forced. `seconds_per_evaluation` < 0: unknown.
void announce_work(const std::string& what, double evaluations, double seconds_per_evaluation, const WorkBudget& budget);

// The fastest of three timed calls, in seconds (one evaluation's cost for the estimate).
double seconds_per_call(const std::function<void()>& call);

}  // namespace liraco::app
