#include "liraco/io/stamp_files.hpp"

#include <cstdio>
#include <sstream>

#include "liraco/io/file_bytes.hpp"
#include "liraco/util/input_error.hpp"

namespace liraco {

bool parse_seconds_as_us(const std::string& text, std::int64_t& time_us) {
  const std::size_t dot = text.find('.');
  const std::string whole = text.substr(0, dot);
  const std::string fraction = dot == std::string::npos ? std::string() : text.substr(dot + 1);
  const auto digits = [](const std::string& s) {
    return s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (whole.empty() || whole.size() > 11 || fraction.size() > 12 || !digits(whole) || !digits(fraction))
    return false;
  std::int64_t us = std::stoll(whole) * 1000000;
  std::int64_t micro = 0, scale = 100000;
  for (std::size_t i = 0; i < fraction.size() && i < 6; ++i, scale /= 10)
    micro += (fraction[i] - '0') * scale;
  if (fraction.size() > 6 && fraction[6] >= '5') ++micro;  // round the nanoseconds
  time_us = us + micro;
  return true;
}

std::map<std::int64_t, std::int64_t> parse_frame_stamps(const std::string& text, const std::string& name) {
  std::map<std::int64_t, std::int64_t> stamps;
  std::istringstream lines(text);
  std::string line;
  for (std::size_t number = 1; std::getline(lines, line); ++number) {
    std::istringstream words(line);
    std::string frame_key, frame, time_key, time, extra;
    if (!(words >> frame_key)) continue;  // a blank line
    words >> frame >> time_key >> time;
    std::int64_t time_us = 0;
    const bool frame_ok =
        !frame.empty() && frame.size() <= 12 && frame.find_first_not_of("0123456789") == std::string::npos;
    if (frame_key != "Frame:" || time_key != "Time:" || !frame_ok || !parse_seconds_as_us(time, time_us) ||
        (words >> extra))
      throw InputError(
          name, "line " + std::to_string(number) + ": expected 'Frame: 000001 Time: 1574859771.744660272'");
    if (!stamps.emplace(std::stoll(frame), time_us).second)
      throw InputError(name, "line " + std::to_string(number) + ": frame " + frame + " is stamped twice");
  }
  if (stamps.empty()) throw InputError(name, "holds no frame stamps");
  return stamps;
}

std::map<std::int64_t, std::int64_t> load_frame_stamps(const std::string& path) {
  return parse_frame_stamps(read_file_text(path), path);
}

std::string format_frame_stamp(std::int64_t frame, std::int64_t time_us) {
  char line[80];
  std::snprintf(line, sizeof(line), "Frame: %06lld Time: %lld.%06lld000\n", static_cast<long long>(frame),
                static_cast<long long>(time_us / 1000000), static_cast<long long>(time_us % 1000000));
  return line;
}

}  // namespace liraco
