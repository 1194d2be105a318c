#include "liraco/io/landscape_checkpoint.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "liraco/util/input_error.hpp"

namespace liraco {
namespace {

constexpr char kMagic[8] = {'L', 'I', 'R', 'A', 'C', 'O', 'C', 'K'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 8 + 4 + 8 + 8;
constexpr std::size_t kRecordOverheadBytes = 4 + 8 + 4 + 8;  // sweep, row, length, checksum
constexpr std::size_t kBytesPerSample = 4 * 8;

std::uint64_t fnv1a(const std::uint8_t* data, std::size_t size) {
  std::uint64_t hash = 1469598103934665603ULL;
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ data[i]) * 1099511628211ULL;
  return hash;
}

void put(std::vector<std::uint8_t>& out, std::uint64_t value, int bytes) {
  for (int b = 0; b < bytes; ++b) out.push_back(static_cast<std::uint8_t>(value >> (8 * b)));
}

std::uint64_t get(const std::uint8_t* p, int bytes) {
  std::uint64_t value = 0;
  for (int b = bytes - 1; b >= 0; --b) value = (value << 8) | p[b];
  return value;
}

std::uint64_t bits_of(double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

double double_of(std::uint64_t bits) {
  double value = 0.0;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

// The record of (sweep, row) at `p` with `available` bytes, if it is whole and good.
bool parse_record(const std::uint8_t* p, std::size_t available, std::size_t sweep, std::size_t row,
                  std::size_t length, CheckpointRow& out) {
  const std::size_t bytes = kRecordOverheadBytes + kBytesPerSample * length;
  if (available < bytes) return false;
  if (get(p, 4) != sweep || get(p + 4, 8) != row || get(p + 12, 4) != length) return false;
  if (get(p + bytes - 8, 8) != fnv1a(p, bytes - 8)) return false;
  const std::uint8_t* values = p + 16;
  out.phi.resize(length);
  out.normalised.resize(length);
  out.objective.resize(length);
  out.contained_points.resize(length);
  for (std::size_t i = 0; i < length; ++i) {
    out.phi[i] = double_of(get(values + 8 * i, 8));
    out.normalised[i] = double_of(get(values + 8 * (length + i), 8));
    out.objective[i] = double_of(get(values + 8 * (2 * length + i), 8));
    out.contained_points[i] = static_cast<std::int64_t>(get(values + 8 * (3 * length + i), 8));
  }
  return true;
}

}  // namespace

std::vector<std::uint8_t> encode_checkpoint_header(std::uint64_t digest) {
  std::vector<std::uint8_t> out(kMagic, kMagic + 8);
  put(out, kVersion, 4);
  put(out, digest, 8);
  put(out, fnv1a(out.data(), out.size()), 8);
  return out;
}

std::vector<std::uint8_t> encode_checkpoint_row(std::size_t sweep, std::size_t row, const CheckpointRow& values) {
  const std::size_t length = values.phi.size();
  std::vector<std::uint8_t> out;
  out.reserve(kRecordOverheadBytes + kBytesPerSample * length);
  put(out, sweep, 4);
  put(out, row, 8);
  put(out, length, 4);
  for (double v : values.phi) put(out, bits_of(v), 8);
  for (double v : values.normalised) put(out, bits_of(v), 8);
  for (double v : values.objective) put(out, bits_of(v), 8);
  for (std::int64_t v : values.contained_points) put(out, static_cast<std::uint64_t>(v), 8);
  put(out, fnv1a(out.data(), out.size()), 8);
  return out;
}

CheckpointContents parse_landscape_checkpoint(const std::vector<std::uint8_t>& bytes, const CheckpointShape& shape) {
  CheckpointContents contents;
  const std::vector<std::uint8_t> header = encode_checkpoint_header(shape.digest);
  if (bytes.size() < kHeaderBytes || !std::equal(header.begin(), header.end(), bytes.begin())) return contents;
  contents.same_run = true;
  contents.rows.resize(shape.rows_per_sweep.size());
  std::size_t offset = kHeaderBytes;
  for (std::size_t sweep = 0; sweep < shape.rows_per_sweep.size(); ++sweep) {
    for (std::size_t row = 0; row < shape.rows_per_sweep[sweep]; ++row) {
      CheckpointRow values;
      if (!parse_record(bytes.data() + offset, bytes.size() - offset, sweep, row, shape.row_length[sweep], values)) {
        contents.good_bytes = offset;
        return contents;
      }
      offset += kRecordOverheadBytes + kBytesPerSample * shape.row_length[sweep];
      contents.rows[sweep].push_back(std::move(values));
    }
  }
  contents.good_bytes = offset;
  return contents;
}

namespace {

std::vector<std::uint8_t> read_all(int fd, const std::string& path) {
  std::vector<std::uint8_t> bytes;
  std::uint8_t buffer[65536];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw InputError(path, std::string("cannot read the checkpoint: ") + std::strerror(errno));
    if (got == 0) return bytes;
    bytes.insert(bytes.end(), buffer, buffer + got);
  }
}

void write_all(int fd, const std::vector<std::uint8_t>& bytes, const std::string& path) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t written = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) throw InputError(path, std::string("cannot write the checkpoint: ") + std::strerror(errno));
    done += static_cast<std::size_t>(written);
  }
}

}  // namespace

bool check_checkpoint_path(const std::string& path) {
  struct stat link_status {};
  if (::lstat(path.c_str(), &link_status) != 0) return false;
  if (S_ISLNK(link_status.st_mode)) throw InputError(path, "is a symbolic link; not writing through it");
  if (!S_ISREG(link_status.st_mode)) throw InputError(path, "is not a regular file; cannot checkpoint there");
  return true;
}

LandscapeCheckpoint::LandscapeCheckpoint(const std::string& path, const CheckpointShape& shape,
                                         CheckpointContents& resumed)
    : path_(path) {
  resumed = {};
  if (check_checkpoint_path(path)) {
    fd_ = ::open(path.c_str(), O_RDWR | O_NOFOLLOW | O_CLOEXEC);
    if (fd_ < 0) throw InputError(path, std::string("cannot open the checkpoint: ") + std::strerror(errno));
    resumed = parse_landscape_checkpoint(read_all(fd_, path), shape);
    if (resumed.same_run) {
      if (::ftruncate(fd_, static_cast<off_t>(resumed.good_bytes)) != 0 ||
          ::lseek(fd_, 0, SEEK_END) < 0)
        throw InputError(path, std::string("cannot cut the checkpoint to its good rows: ") + std::strerror(errno));
      return;
    }
    ::close(fd_);
    fd_ = -1;
    resumed = {};
    ::unlink(path.c_str());  // another run's: start afresh (unlink never follows a link)
  }
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path, std::string("cannot create the checkpoint: ") + std::strerror(errno));
  write_all(fd_, encode_checkpoint_header(shape.digest), path);
  resumed.same_run = true;
  resumed.rows.resize(shape.rows_per_sweep.size());
  resumed.good_bytes = kHeaderBytes;
}

LandscapeCheckpoint::~LandscapeCheckpoint() {
  if (fd_ >= 0) ::close(fd_);
}

void LandscapeCheckpoint::append(std::size_t sweep, std::size_t row, const CheckpointRow& values) {
  write_all(fd_, encode_checkpoint_row(sweep, row, values), path_);
}

void LandscapeCheckpoint::remove() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(path_.c_str());
}

}  // namespace liraco
