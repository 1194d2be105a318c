#pragma once
// What every resume checkpoint (OUT.partial) shares: little-endian fields, an FNV-1a checksum
// per header and record, and a file opened without following links that is resumed (cut back
// to its good bytes) when it belongs to this run, or else started afresh.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace liraco {

std::uint64_t checkpoint_checksum(const std::uint8_t* data, std::size_t size);
void put_checkpoint_field(std::vector<std::uint8_t>& out, std::uint64_t value, int bytes);
std::uint64_t get_checkpoint_field(const std::uint8_t* p, int bytes);
void put_checkpoint_double(std::vector<std::uint8_t>& out, double value);
double get_checkpoint_double(const std::uint8_t* p);
void put_checkpoint_checksum(std::vector<std::uint8_t>& out);  // of everything in `out` so far
// The digest a header carries: of a run's description (every setting that changes its results).
std::uint64_t checkpoint_digest(const std::string& description);

// Eight magic bytes, a version, the run's digest and the header's checksum.
constexpr std::size_t kCheckpointHeaderBytes = 8 + 4 + 8 + 8;
std::vector<std::uint8_t> encode_checkpoint_header(const char (&magic)[9], std::uint32_t version, std::uint64_t digest);

// Bytes read in order, from memory or a file; `read` fills up to `size` bytes and says how many
// (fewer only at the end).
class CheckpointSource {
 public:
  virtual ~CheckpointSource() = default;
  virtual std::size_t read(std::uint8_t* out, std::size_t size) = 0;
  // `size` bytes into `out`; false (and `out` unspecified) when fewer are left.
  bool read_exactly(std::vector<std::uint8_t>& out, std::size_t size);
};

class BytesSource final : public CheckpointSource {
 public:
  explicit BytesSource(const std::vector<std::uint8_t>& bytes) : bytes_(bytes) {}
  std::size_t read(std::uint8_t* out, std::size_t size) override;

 private:
  const std::vector<std::uint8_t>& bytes_;
  std::size_t at_ = 0;
};

// A checkpoint file read from its start, buffered, opened without following links; throws
// InputError when it cannot be opened or read.
class FileSource final : public CheckpointSource {
 public:
  explicit FileSource(const std::string& path);
  FileSource(int fd, const std::string& path) : fd_(fd), owned_(false), path_(path) {}  // reads `fd` (not closed)
  ~FileSource() override;
  FileSource(const FileSource&) = delete;
  FileSource& operator=(const FileSource&) = delete;
  std::size_t read(std::uint8_t* out, std::size_t size) override;

 private:
  int fd_ = -1;
  bool owned_ = true;
  std::string path_;
  std::vector<std::uint8_t> buffer_;
  std::size_t buffered_ = 0, at_ = 0;
};

// True when a checkpoint file exists at `path`; throws InputError when something there is not
// one a run may use (a symbolic link, a folder). Callers that write other files first check early.
bool check_checkpoint_path(const std::string& path);

class CheckpointFile {
 public:
  // Reads what a file holds and says how many of its leading bytes are this run's good header
  // and records (0: not this run's).
  using Reader = std::function<std::size_t(CheckpointSource& source)>;
  // Resumes `path` when `read` finds this run's header there (the file is cut back to its good
  // bytes), or creates it holding `header` and has `read` read that. Throws InputError for a
  // link or a non-file there, or an I/O failure.
  CheckpointFile(const std::string& path, const std::vector<std::uint8_t>& header, const Reader& read);
  ~CheckpointFile();
  CheckpointFile(const CheckpointFile&) = delete;
  CheckpointFile& operator=(const CheckpointFile&) = delete;
  // One write per record, so a kill leaves at most one partial record.
  void append(const std::vector<std::uint8_t>& record);
  void remove();  // the run is finished

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace liraco
