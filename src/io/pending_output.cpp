#include "liraco/io/pending_output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "liraco/util/input_error.hpp"

namespace fs = std::filesystem;

namespace liraco {

PendingOutput::PendingOutput(std::string final_path) : final_path_(std::move(final_path)) {
  if (final_path_.empty()) throw InputError("(empty path)", "an output path must name a file");
  const fs::path target(final_path_);
  std::error_code error;
  if (fs::is_directory(fs::symlink_status(target, error)))
    throw InputError(final_path_, "is a folder; an output file was expected");
  if (!target.has_filename()) throw InputError(final_path_, "an output path must name a file");
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::string hidden_name(1, '.');
  hidden_name.append(target.filename().string()).append(".XXXXXX");
  const std::string pattern = (folder / hidden_name).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  fd_ = mkostemp(name.data(), O_CLOEXEC);
  if (fd_ < 0) throw InputError(final_path_, std::string("cannot create a file in its folder: ") + std::strerror(errno));
  temporary_path_ = name.data();
  fchmod(fd_, 0644);  // mkstemp makes it 0600; an output is as readable as any file the user writes
}

PendingOutput::~PendingOutput() {
  close_descriptor();
  if (!committed_ && !temporary_path_.empty()) ::unlink(temporary_path_.c_str());
}

void PendingOutput::close_descriptor() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void PendingOutput::write(const std::string& contents) {
  if (fd_ < 0) throw InputError(final_path_, "internal: the temporary file is closed");
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t written = ::write(fd_, data, left);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) throw InputError(final_path_, std::string("write failed: ") + std::strerror(errno));
    data += written;
    left -= static_cast<std::size_t>(written);
  }
}

void PendingOutput::release_name() {
  close_descriptor();
  ::unlink(temporary_path_.c_str());
}

void PendingOutput::commit() {
  close_descriptor();
  if (::rename(temporary_path_.c_str(), final_path_.c_str()) != 0)
    throw InputError(final_path_, std::string("cannot rename into place: ") + std::strerror(errno));
  committed_ = true;
}

void check_output_writable(const std::string& final_path) { PendingOutput probe(final_path); }

void create_output_folder(const std::string& folder) {
  if (folder.empty()) throw InputError("(empty path)", "an output folder must be named");
  std::error_code error;
  fs::create_directories(folder, error);
  if (error) throw InputError(folder, "cannot create the folder: " + error.message());
  if (fs::is_symlink(fs::symlink_status(folder, error)))
    throw InputError(folder, "is a symbolic link; not writing through it");
  if (!fs::is_directory(fs::status(folder, error))) throw InputError(folder, "is not a folder");
}

}  // namespace liraco
