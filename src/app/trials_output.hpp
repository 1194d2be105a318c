#pragma once
// A TrialsResult in HDF5 (docs/hdf5-schema.md, trials.h5): shared by trials and study.
#include <string>

#include "liraco/io/hdf5_file.hpp"
#include "liraco/pipeline/trials.hpp"

namespace liraco::app {

// Under `group` ("" for the root): start_xi, end_xi, truth_xi, objectives, evaluations,
// trial_seed, reported_sigma, success, and the summary attributes.
void write_trials_result(Hdf5File& file, const std::string& group, const TrialsResult& r);

}  // namespace liraco::app
