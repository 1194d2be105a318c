#pragma once
// Stamp files that give each numbered frame its time (RADIATE's Navtech_Polar.txt, velo_lidar.txt):
//   Frame: 000001 Time: 1574859771.744660272
// one line per frame, the time in UNIX seconds.
#include <cstdint>
#include <map>
#include <string>

namespace liraco {

// Frame number -> time [us]. Throws InputError naming the file and the line for a line of another
// form, a repeated frame, or no frames.
std::map<std::int64_t, std::int64_t> parse_frame_stamps(const std::string& text, const std::string& name);
std::map<std::int64_t, std::int64_t> load_frame_stamps(const std::string& path);
std::string format_frame_stamp(std::int64_t frame, std::int64_t time_us);  // one line, with its newline

// "1574859771.744660272" -> 1574859771744660 (rounded to the microsecond); nothing when the
// text is not a non-negative decimal number of seconds.
bool parse_seconds_as_us(const std::string& text, std::int64_t& time_us);

}  // namespace liraco
