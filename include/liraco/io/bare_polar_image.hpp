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

struct BarePolarReading {
  bool azimuths_in_columns = false;
  int azimuth_count = 0;           // 0: the image's; otherwise the image must have this many
  double first_azimuth_deg = 0.0;  // of row (column) 0; the azimuths advance 360 deg / count
  StampInSweep stamp_in_sweep = StampInSweep::kMiddle;
  double sweep_period_s = 0.25;  // the rows' times are spread evenly over it
};
BarePolarReading bare_polar_reading(const RadarLayoutDescription& radar);

// Throws InputError naming `name` when the image has fewer than 2 azimuths or bins, or not the
// azimuth count asked for.
RadarSweep sweep_from_bare_image(const GrayImage& image, const BarePolarReading& reading,
                                 std::int64_t stamp_us, const std::string& name);
// The power bytes of a sweep as a bare image (the simulator's writer).
GrayImage bare_image_from_sweep(const RadarSweep& sweep, bool azimuths_in_columns);

}  // namespace liraco
