#pragma once
// calibration.json for a baseline: calibrate's shape (the estimate beside the guess, the truth
// and the error against it) with what the method estimates named, and null errors for the
// parameters it keeps at the guess.
#include <nlohmann/json.hpp>
#include <string>

#include "liraco/baseline/baseline.hpp"
#include "liraco/io/dataset.hpp"

namespace liraco {

nlohmann::json baseline_record(const Dataset& dataset, const MountRotation& mount,
                               const BaselineResult& result, const BaselineOptions& options,
                               const std::string& init_source);

}  // namespace liraco
