#include "liraco/util/seeded_random.hpp"

#include <cmath>

namespace liraco {

double SeededRandom::normal() {
  const double u1 = 1.0 - uniform01();  // (0, 1]
  const double u2 = uniform01();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

}  // namespace liraco
