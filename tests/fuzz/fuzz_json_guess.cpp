// libFuzzer: the JSON guess readers (--init FILE, --centre FILE:initial) must throw InputError
// or give a finite rigid transform within limits, whatever the JSON's shape or depth.
#include <cstdint>
#include <string>

#include "liraco/geometry/extrinsic.hpp"
#include "liraco/io/extrinsic_file.hpp"
#include "liraco/util/input_error.hpp"
#include "fuzz_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    check_extrinsic(liraco::parse_extrinsic_text(text, "fuzz.json"));
  } catch (const liraco::InputError&) {
  }
  try {
    check_extrinsic(liraco::parse_result_guess(text, "fuzz.json"));
  } catch (const liraco::InputError&) {
  }
  return 0;
}
