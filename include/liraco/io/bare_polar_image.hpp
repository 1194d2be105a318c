#pragma once
// A polar radar image with no metadata (RADIATE, MulRan, the LiRaCo authors' JPEGs): the power
// bytes only, one row (or column) per azimuth. Its rows' times and angles are made from the file's
// stamp and the layout's description of the sweep.
#include <cstdint>
#include <string>

#include "liraco/data/radar_sweep.hpp"
#include "liraco/io/gray_image.hpp"
#include "liraco/io/layout_description.hpp"

namespace liraco {

// The rows' times and angles from the layout's azimuths_in_columns, azimuth_count (0: the image's),
// first_azimuth_deg, stamp_in_sweep and sweep_period_s (spread evenly). Throws InputError naming `name` when the image has fewer than 2 azimuths or bins, or not the
// azimuth count asked for.
RadarSweep sweep_from_bare_image(const GrayImage& image, const RadarLayoutDescription& reading,
                                 std::int64_t stamp_us, const std::string& name);
// The power bytes of a sweep as a bare image (the simulator's writer).
GrayImage bare_image_from_sweep(const RadarSweep& sweep, bool azimuths_in_columns);

}  // namespace liraco
