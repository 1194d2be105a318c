// libFuzzer: the landscape resume reader never throws or reads out of bounds, and what it
// accepts re-encodes to exactly the bytes it counted good (so a resumed run holds the rows the
// file really held, no more).
#include <cstdint>
#include <cstring>
#include <vector>

#include "liraco/io/landscape_checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);
  liraco::CheckpointShape shape;
  shape.digest = 0x1234abcd5678ef01ULL;
  shape.rows_per_sweep = {1, 3, 2};
  shape.row_length = {5, 3, 1};
  const liraco::CheckpointContents contents = liraco::parse_landscape_checkpoint(bytes, shape);
  if (!contents.same_run) {
    if (!contents.rows.empty()) __builtin_trap();
    return 0;
  }
  std::vector<std::uint8_t> encoded = liraco::encode_checkpoint_header(shape.digest);
  bool gap = false;
  for (std::size_t s = 0; s < contents.rows.size(); ++s) {
    if (contents.rows[s].size() > shape.rows_per_sweep[s] || (gap && !contents.rows[s].empty())) __builtin_trap();
    for (std::size_t r = 0; r < contents.rows[s].size(); ++r) {
      const auto record = liraco::encode_checkpoint_row(s, r, contents.rows[s][r]);
      encoded.insert(encoded.end(), record.begin(), record.end());
    }
    gap = gap || contents.rows[s].size() < shape.rows_per_sweep[s];
  }
  if (encoded.size() != contents.good_bytes || encoded.size() > bytes.size() ||
      std::memcmp(encoded.data(), bytes.data(), encoded.size()) != 0)
    __builtin_trap();
  return 0;
}
