#pragma once
// The baselines' options, shared by `baseline` and `compare`.
#include <CLI/CLI.hpp>

#include "liraco/baseline/baseline.hpp"

namespace liraco::app {

// --bev-resolution, --bev-extent, --band, --max-shift, --icp-*; --v-th too unless the command
// takes it from its engine options.
void add_baseline_options(CLI::App& command, BaselineOptions& options, bool with_v_threshold);
void check_baseline_options(
    const BaselineOptions& options);  // throws std::invalid_argument naming the option

}  // namespace liraco::app
