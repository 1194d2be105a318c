#pragma once
// The weight codes of a grid's cells (0 empty, 1 weak, 2 strong), two bits each, four to a byte:
// a 400 x 1680 sweep takes 168 KiB, so it stays in a core's L2 cache while the cost kernel
// streams the frame's points past it (one byte per cell, 672 KiB, did not).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace liraco {

class CellCodes {
 public:
  void assign_empty(std::size_t cells) { bytes_.assign(cells / 4 + 1, 0); }
  std::uint8_t operator[](std::size_t cell) const {
    return static_cast<std::uint8_t>((bytes_[cell >> 2] >> shift(cell)) & 3u);
  }
  void set(std::size_t cell, std::uint8_t code) {  // code < 4
    std::uint8_t& byte = bytes_[cell >> 2];
    byte = static_cast<std::uint8_t>((byte & ~(3u << shift(cell))) | ((code & 3u) << shift(cell)));
  }

 private:
  static unsigned shift(std::size_t cell) { return 2u * static_cast<unsigned>(cell & 3u); }
  std::vector<std::uint8_t> bytes_;
};

}  // namespace liraco
