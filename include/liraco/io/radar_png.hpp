#pragma once
// Navtech polar radar PNG, "Oxford layout" (ORR, Boreas, MulRan): one row per azimuth;
// bytes 0-7 int64 LE time [us], 8-9 uint16 LE encoder count, 10 a flag, 11.. power per bin.
#include <cstdint>
#include <string>
#include <vector>

#include "liraco/data/radar_sweep.hpp"

namespace liraco {

constexpr int kOxfordMetaColumns = 11;

enum class RadarFlagMeaning {
  kValidFlag,      // ORR: 255 = measured, else interpolated
  kUnused,         // Boreas
  kChirpDirection  // Boreas-RT: alternates 255 / 0, not a validity flag
};

// Decodes the PNG bytes; `name` is used in error messages. Throws InputError.
RadarSweep decode_oxford_radar_png(const std::vector<std::uint8_t>& png_bytes,
                                   const std::string& name);
RadarSweep load_oxford_radar_png(const std::string& path);

// Byte 10 alternates 255 / 0 row by row (Boreas-RT's chirp direction).
bool flag_byte_alternates(const RadarSweep& sweep);
void apply_flag_meaning(RadarSweep& sweep, RadarFlagMeaning meaning);

// Encodes a sweep back into the Oxford layout (used by writers of simulated data).
std::vector<std::uint8_t> encode_oxford_radar_png(const RadarSweep& sweep);
void write_oxford_radar_png(const std::string& path, const RadarSweep& sweep);

}  // namespace liraco
