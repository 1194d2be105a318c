#pragma once
// Which value of the cost the searches maximise (docs/design.md, "Cost variants").
#include <string>

namespace liraco {

enum class Objective {
  kPhi,         // the paper's sum of H * I over contained points
  kNormalised,  // phi / (sum of H over in-band points)
  kCoverage,    // per radar cell, occupied cells covered minus empty cells covered (cell_coverage.hpp)
};
Objective objective_from_name(const std::string& name);  // throws std::invalid_argument
const char* objective_name(Objective objective);

struct CoverageOptions {
  // s0: a cell holding restrainer-weighted LiDAR weight S counts 1 - exp(-S / s0); with the
  // parabolic restrainer one point at the band's centre covers 96% of a cell.
  double saturation_weight = 0.3;
  // lambda: what a covered empty cell costs against a covered occupied cell of I = 1.
  double false_alarm_weight = 1.0;
  void validate() const;  // throws std::invalid_argument
};

}  // namespace liraco
