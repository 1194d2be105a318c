#pragma once
// The provenance a landscape file records on its root group: every engine setting (engine_cli's
// own list), the dataset and the index. Both `landscape` and `calibrate`'s curves write it; a
// resumed run must match it.
#include <string>

#include "engine_cli.hpp"
#include "liraco/cost/cost_function.hpp"
#include "liraco/io/dataset.hpp"
#include "liraco/search/landscape.hpp"

namespace liraco::app {

LandscapeMetadata landscape_metadata(const Dataset& dataset, const EngineCli& engine, const std::string& pairing,
                                     const CostFunction& cost, const std::string& centre_source);

}  // namespace liraco::app
