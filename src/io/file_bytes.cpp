#include "liraco/io/file_bytes.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "liraco/util/input_error.hpp"
#include "liraco/io/pending_output.hpp"

namespace liraco {

namespace {

// Only regular files are read (a FIFO or a device would block or never end), and none larger
// than any sensor file or result is.
constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t{1} << 30;

void check_readable_file(const std::string& path) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status)) throw InputError(path, "cannot open: no such file");
  if (std::filesystem::is_directory(status)) throw InputError(path, "is a folder, not a file");
  if (!std::filesystem::is_regular_file(status)) throw InputError(path, "is not a regular file");
  if (std::filesystem::file_size(path, error) > kMaxInputBytes) throw InputError(path, "is larger than 1 GiB");
}

}  // namespace

std::vector<std::uint8_t> read_file_bytes(const std::string& path) {
  check_readable_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

std::string read_file_text(const std::string& path) {
  check_readable_file(path);
  std::ifstream in(path);
  if (!in) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  PendingOutput output(path);
  output.write(contents);
  output.commit();
}

std::int64_t timestamp_from_file_name(const std::string& path) {
  const std::string stem = std::filesystem::path(path).stem().string();
  if (stem.empty() || stem.size() > 19 ||
      stem.find_first_not_of("0123456789") != std::string::npos)
    throw InputError(path, "file name is not a timestamp in microseconds");
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(stem.data(), stem.data() + stem.size(), value);
  if (error != std::errc() || end != stem.data() + stem.size())
    throw InputError(path, "file name is not a timestamp in microseconds");
  return value;
}

}  // namespace liraco
