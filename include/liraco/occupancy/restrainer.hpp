#pragma once
// Height restrainer H(z, h) for a point at height z inside a frustum of height h (DESIGN.md).
#include <algorithm>
#include <string>

namespace liraco {

enum class Restrainer {
  kParabolic,  // H = 1 - (2z/h)^2: 1 at the centre, 0 at the faces (default)
  kPaper,      // H = h^2 / (2 d_u^2 d_l^2) as printed, d_u = h/2 - z, d_l = z + h/2
  kBox,        // H = 1 (the indicator alone)
  kAuthors,    // H = (h/2)^2 / ((h/2)^2 + z^2), the form of the authors' public code: 1 at the centre,
               // 1/2 at the faces -- a broad-tailed response between the parabola and the box
};
Restrainer restrainer_from_name(const std::string& name);  // throws std::invalid_argument
const char* restrainer_name(Restrainer restrainer);

// The paper's H diverges at the faces; each distance is floored at g = this share of h, which
// caps H at 1 / (2 g^2 (1-g)^2 h^2), about 220 / h^2 (the centre value is 8 / h^2).
constexpr double kPaperRestrainerGuard = 0.05;

// half_height = h / 2 = r tan(dB_V / 2); |z| <= half_height is assumed. Branch-free per case, so
// the cost kernel's batch loop vectorises it.
__attribute__((always_inline)) inline double restrainer_value(Restrainer restrainer, double z, double half_height) {
  switch (restrainer) {
    case Restrainer::kParabolic: {
      const double s = z / half_height;
      return 1.0 - s * s;
    }
    case Restrainer::kPaper: {
      const double h = 2.0 * half_height;
      const double floor = kPaperRestrainerGuard * h;
      const double d_upper = half_height - z < floor ? floor : half_height - z;
      const double d_lower = z + half_height < floor ? floor : z + half_height;
      return h * h / (2.0 * d_upper * d_upper * d_lower * d_lower);
    }
    case Restrainer::kBox:
      return 1.0;
    case Restrainer::kAuthors: {
      const double hh = half_height * half_height;
      return hh / (hh + z * z);
    }
  }
  return 0.0;
}

}  // namespace liraco
