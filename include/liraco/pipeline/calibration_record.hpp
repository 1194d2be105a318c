#pragma once
// What calibration.json holds (docs/hdf5-schema.md, "Calibration result"): the estimate beside
// the guess (4x4, xi, quaternion), the cost at both, every start or global optimum, the
// uncertainty with its parts, the options, the truth and the error against it when known.
#include <nlohmann/json.hpp>
#include <string>

#include "liraco/pipeline/calibrate_dataset.hpp"

namespace liraco {

// `reading_options`: how the caller read the dataset and built the cost (merged into "options").
nlohmann::json calibration_record(const Dataset& dataset, const MountRotation& mount, const DatasetCalibration& calibration,
                                  const PipelineSettings& settings, const std::string& init_source,
                                  const nlohmann::json& reading_options);

}  // namespace liraco
