#pragma once
// The alternative sensor models whose optima give the model-induced spread (search/model_spread.hpp):
// what a real Navtech radar and LiDAR differ in that the cost cannot learn from the data.
//
//   vertical beamwidth x0.78, x1.33   the 3 dB elevation width of real units, 1.4-2.4 deg around the
//                                     nominal 1.8 (their side lobes widen the effective band too)
//   restrainer box / parabolic        a flat elevation response against a peaked one (the other one)
//   beam-density weighting toggled    each LiDAR point weighed by the elevation spacing of its ring
//                                     or not: whether the LiDAR's dense rings pull the tilt
//   objective coverage / phi          each occupied cell counted once (saturating) against every
//                                     point counted: whether the points' vertical distribution
//                                     inside the band pulls t_z (phi's restrainer centres the band
//                                     on the point mass; on the simulated family phi's t_z sat
//                                     0.04-0.16 m low under every beam model, coverage's did not)
#include "liraco/io/dataset.hpp"
#include "liraco/pipeline/engine_settings.hpp"
#include "liraco/search/model_spread.hpp"

namespace liraco {

// The engine settings of each variant, with its name.
std::vector<std::pair<std::string, EngineSettings>> model_variant_settings(const EngineSettings& engine);

// The variants on `dataset` (which must outlive the result), built one at a time.
ModelVariants model_variants_of(const Dataset& dataset, const EngineSettings& engine);

}  // namespace liraco
