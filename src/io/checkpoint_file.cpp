#include "liraco/io/checkpoint_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>

#include "liraco/util/input_error.hpp"

namespace liraco {

std::uint64_t checkpoint_checksum(const std::uint8_t* data, std::size_t size) {
  std::uint64_t hash = 1469598103934665603ULL;
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ data[i]) * 1099511628211ULL;
  return hash;
}

void put_checkpoint_field(std::vector<std::uint8_t>& out, std::uint64_t value, int bytes) {
  for (int b = 0; b < bytes; ++b) out.push_back(static_cast<std::uint8_t>(value >> (8 * b)));
}

std::uint64_t get_checkpoint_field(const std::uint8_t* p, int bytes) {
  std::uint64_t value = 0;
  for (int b = bytes - 1; b >= 0; --b) value = (value << 8) | p[b];
  return value;
}

void put_checkpoint_double(std::vector<std::uint8_t>& out, double value) {
  put_checkpoint_field(out, std::bit_cast<std::uint64_t>(value), 8);
}

double get_checkpoint_double(const std::uint8_t* p) { return std::bit_cast<double>(get_checkpoint_field(p, 8)); }

void put_checkpoint_checksum(std::vector<std::uint8_t>& out) {
  put_checkpoint_field(out, checkpoint_checksum(out.data(), out.size()), 8);
}

std::uint64_t checkpoint_digest(const std::string& description) {
  return checkpoint_checksum(reinterpret_cast<const std::uint8_t*>(description.data()), description.size());
}

std::vector<std::uint8_t> encode_checkpoint_header(const char (&magic)[9], std::uint32_t version, std::uint64_t digest) {
  std::vector<std::uint8_t> out(magic, magic + 8);
  put_checkpoint_field(out, version, 4);
  put_checkpoint_field(out, digest, 8);
  put_checkpoint_checksum(out);
  return out;
}

bool CheckpointSource::read_exactly(std::vector<std::uint8_t>& out, std::size_t size) {
  out.resize(size);
  std::size_t got = 0;
  while (got < size) {
    const std::size_t n = read(out.data() + got, size - got);
    if (n == 0) return false;
    got += n;
  }
  return true;
}

std::size_t BytesSource::read(std::uint8_t* out, std::size_t size) {
  const std::size_t n = std::min(size, bytes_.size() - at_);
  std::copy(bytes_.begin() + static_cast<std::ptrdiff_t>(at_), bytes_.begin() + static_cast<std::ptrdiff_t>(at_ + n), out);
  at_ += n;
  return n;
}

FileSource::FileSource(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd_ < 0) throw InputError(path, std::string("cannot open the checkpoint: ") + std::strerror(errno));
}

FileSource::~FileSource() {
  if (owned_ && fd_ >= 0) ::close(fd_);
}

std::size_t FileSource::read(std::uint8_t* out, std::size_t size) {
  std::size_t done = 0;
  while (done < size) {
    if (at_ == buffered_) {
      buffer_.resize(1 << 16);
      ssize_t got = 0;
      do got = ::read(fd_, buffer_.data(), buffer_.size());
      while (got < 0 && errno == EINTR);
      if (got < 0) throw InputError(path_, std::string("cannot read the checkpoint: ") + std::strerror(errno));
      if (got == 0) return done;
      buffered_ = static_cast<std::size_t>(got);
      at_ = 0;
    }
    const std::size_t n = std::min(size - done, buffered_ - at_);
    std::copy(buffer_.begin() + static_cast<std::ptrdiff_t>(at_), buffer_.begin() + static_cast<std::ptrdiff_t>(at_ + n), out + done);
    at_ += n;
    done += n;
  }
  return done;
}

namespace {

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

CheckpointFile::CheckpointFile(const std::string& path, const std::vector<std::uint8_t>& header, const Reader& read)
    : path_(path) {
  if (check_checkpoint_path(path)) {
    fd_ = ::open(path.c_str(), O_RDWR | O_NOFOLLOW | O_CLOEXEC);
    if (fd_ < 0) throw InputError(path, std::string("cannot open the checkpoint: ") + std::strerror(errno));
    std::size_t good = 0;
    {
      FileSource source(fd_, path);
      good = read(source);
    }
    if (good > 0) {
      if (::ftruncate(fd_, static_cast<off_t>(good)) != 0 || ::lseek(fd_, 0, SEEK_END) < 0)
        throw InputError(path, std::string("cannot cut the checkpoint to its good records: ") + std::strerror(errno));
      return;
    }
    ::close(fd_);
    fd_ = -1;
    ::unlink(path.c_str());  // another run's: start afresh (unlink never follows a link)
  }
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path, std::string("cannot create the checkpoint: ") + std::strerror(errno));
  write_all(fd_, header, path);
  BytesSource source(header);
  read(source);
}

CheckpointFile::~CheckpointFile() {
  if (fd_ >= 0) ::close(fd_);
}

void CheckpointFile::append(const std::vector<std::uint8_t>& record) { write_all(fd_, record, path_); }

void CheckpointFile::remove() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(path_.c_str());
}

}  // namespace liraco
