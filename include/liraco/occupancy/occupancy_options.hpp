#pragma once
#include <cstdint>
#include <optional>

namespace liraco {

// How radar pixels become weighted occupancy frusta (DESIGN.md, "Radar occupancy grid").
struct OccupancyOptions {
  double v_threshold = 50.0;  // intensity > V_th: occupied, weight weak_weight (0-255 scale)
  double w_threshold = 80.0;  // intensity > W_th: weight strong_weight
  double weak_weight = 1.0;
  double strong_weight = 1.5;
  double vertical_beamwidth_deg = 1.8;    // dB_V
  double horizontal_beamwidth_deg = 0.9;  // dB_H
  double max_range_m = 100.0;
  std::optional<double> min_range_m;  // default: the dataset's (Boreas 2.5 m, ORR 0)

  // Throws std::invalid_argument with one line naming the bad option.
  void validate() const;
  bool operator==(const OccupancyOptions&) const = default;
  // 2: above W_th (strong_weight), 1: above V_th (weak_weight), 0: not occupied.
  std::uint8_t weight_code_of(unsigned intensity) const {
    if (intensity > w_threshold) return 2;
    if (intensity > v_threshold) return 1;
    return 0;
  }
};

}  // namespace liraco
