#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace liraco {

// Reads a whole file; throws InputError naming the path when it cannot.
std::vector<std::uint8_t> read_file_bytes(const std::string& path);
std::string read_file_text(const std::string& path);
// Writes through a fresh temporary sibling and renames (pending_output.hpp), so a reader never
// sees half a file and no planted link is followed.
void write_file_atomically(const std::string& path, const std::string& contents);
// The integer a file name states before its extension ("1547131046353776.png" -> 1547131046353776).
std::int64_t timestamp_from_file_name(const std::string& path);

}  // namespace liraco
