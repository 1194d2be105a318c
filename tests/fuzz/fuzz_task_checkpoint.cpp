// libFuzzer: the task resume reader never throws or reads out of bounds, and what it accepts is
// a prefix of the file that holds only whole, checksummed records (so a resumed run holds the
// results the file really held, no more).
#include <cstdint>
#include <cstring>
#include <vector>

#include "liraco/io/task_checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);
  constexpr std::uint64_t kDigest = 0x1234abcd5678ef01ULL;
  const liraco::TaskCheckpointContents contents = liraco::parse_task_checkpoint(bytes, kDigest);
  if (!contents.same_run) {
    if (!contents.results.empty() || contents.good_bytes != 0) __builtin_trap();
    return 0;
  }
  if (contents.good_bytes > bytes.size()) __builtin_trap();
  // Re-reading the good prefix gives the same results, and each result re-encodes to a record
  // found in that prefix.
  const std::vector<std::uint8_t> good(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(contents.good_bytes));
  const liraco::TaskCheckpointContents again = liraco::parse_task_checkpoint(good, kDigest);
  if (again.results != contents.results || again.good_bytes != good.size()) __builtin_trap();
  for (const auto& [key, result] : contents.results) {
    const std::vector<std::uint8_t> record = liraco::encode_task_record(key.first, key.second, result);
    bool found = false;
    for (std::size_t at = liraco::kCheckpointHeaderBytes; !found && at + record.size() <= good.size(); ++at)
      found = std::memcmp(good.data() + at, record.data(), record.size()) == 0;
    if (!found) __builtin_trap();
  }
  return 0;
}
