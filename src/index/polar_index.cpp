#include "liraco/index/polar_index.hpp"

#include <stdexcept>

namespace liraco {

PolarIndex::PolarIndex(const OccupancyGrid& grid) : grid_(grid) {
  if (!polar_index_applies(grid))
    throw std::invalid_argument("the polar index needs regular azimuths and dB_H <= the row spacing");
}

}  // namespace liraco
