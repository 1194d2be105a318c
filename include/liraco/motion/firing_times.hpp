#pragma once
// The firing times of a deskewed scan's points, 16 bits each: every time is the scan's earliest
// plus a whole number of steps of (latest - earliest) / 65535, so it is off by at most
// span / 131070 -- 0.4 us for a 20 Hz spin, 0.8 us for 10 Hz, under 20 um of deskew at 20 m/s:
// the size of the float coordinates' own rounding at 100 m. Held at half a float's size, so a
// compensated point costs 14 bytes beside its direction group's share (issue 20: 16 at most).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace liraco {

inline constexpr double kFiringTimeSteps = 65535.0;

// A packed time: the one formula FiringTimes::at_s and the cost kernel's deskew loop use.
inline double firing_time_s(double first_s, double step_s, std::uint16_t tick) {
  return first_s + step_s * static_cast<double>(tick);
}

struct FiringTimes {
  double first_s = 0.0;  // the earliest time
  double step_s = 0.0;   // the span over kFiringTimeSteps; 0 when every point fired at once
  std::vector<std::uint16_t> ticks;
  std::size_t size() const { return ticks.size(); }
  bool empty() const { return ticks.empty(); }
  double at_s(std::size_t i) const { return firing_time_s(first_s, step_s, ticks[i]); }
  std::size_t bytes() const { return sizeof(std::uint16_t) * ticks.size(); }
};

// Throws std::invalid_argument for a time that is not finite.
FiringTimes pack_firing_times(const std::vector<float>& times_s);

}  // namespace liraco
