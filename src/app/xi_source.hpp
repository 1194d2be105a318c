#pragma once
// Where a command takes a parameter vector from: "truth" (the dataset's calibration), a result
// or calibration file (FILE, or FILE:initial for a result's initial guess), or xi text.
#include <string>

#include "liraco/io/dataset.hpp"

namespace liraco::app {

Xi resolve_xi(const std::string& source, const Dataset& dataset, const MountRotation& mount);

}  // namespace liraco::app
