// libFuzzer: the text extrinsic readers (Boreas 4x4, ORR x y z r p y, an --init-xi list) must
// throw or give a finite rigid transform within limits.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "liraco/geometry/extrinsic.hpp"
#include "liraco/io/calib_files.hpp"
#include "liraco/util/input_error.hpp"
#include "fuzz_checks.hpp"

namespace {

template <typename Reader>
void try_reader(const Reader& reader) {
  try {
    check_extrinsic(reader());
  } catch (const liraco::InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try_reader([&] { return liraco::parse_boreas_transform(text, "fuzz.txt"); });
  try_reader([&] { return liraco::parse_orr_extrinsic(text, "fuzz.txt"); });
  try {
    const liraco::Xi xi = liraco::parse_xi(text);
    for (int i = 0; i < 6; ++i)
      if (!std::isfinite(xi[i]) || std::abs(xi[i]) > 360.0) __builtin_trap();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
