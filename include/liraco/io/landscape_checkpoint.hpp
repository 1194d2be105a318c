#pragma once
// The checkpoint of a landscape run (OUT.partial): a header with the run's digest, then one
// record per evaluated row, each with its own checksum. A row counts as done only when its
// record is whole, is the next row in order, has the row's length and its checksum holds, so a
// file that was cut mid-write, tampered with or claims more than it holds resumes from its last
// good row. Opened without following links; a link there is refused.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "liraco/io/checkpoint_file.hpp"

namespace liraco {

struct CheckpointRow {
  std::vector<double> phi, normalised, objective;
  std::vector<std::int64_t> contained_points;
};

// The rows a run evaluates: per sweep, how many rows and how long each is.
struct CheckpointShape {
  std::uint64_t digest = 0;
  std::vector<std::size_t> rows_per_sweep;
  std::vector<std::size_t> row_length;
};

struct CheckpointContents {
  bool same_run = false;                       // the header is whole and its digest matches
  std::vector<std::vector<CheckpointRow>> rows;  // per sweep, the good rows from row 0
  std::size_t good_bytes = 0;                  // the header and the good records
};

// Reads a landscape checkpoint's good rows from `source`, in sweep then row order.
class LandscapeCheckpointReader {
 public:
  LandscapeCheckpointReader(CheckpointSource& source, const CheckpointShape& shape);
  bool same_run() const { return same_run_; }  // the header is whole and its digest matches
  // The next row into (sweep, row, values); false at the end or the first record that is not
  // whole, in order, of its row's length and with its checksum.
  bool next(std::size_t& sweep, std::size_t& row, CheckpointRow& values);
  std::size_t good_bytes() const { return good_bytes_; }

 private:
  CheckpointSource& source_;
  const CheckpointShape& shape_;
  bool same_run_ = false;
  std::size_t sweep_ = 0, row_ = 0, good_bytes_ = 0;
  std::vector<std::uint8_t> record_;
};

// Never throws: bytes of any kind give the good rows they hold (none for a foreign file).
CheckpointContents parse_landscape_checkpoint(const std::vector<std::uint8_t>& bytes, const CheckpointShape& shape);
std::vector<std::uint8_t> encode_checkpoint_header(std::uint64_t digest);
std::vector<std::uint8_t> encode_checkpoint_row(std::size_t sweep, std::size_t row, const CheckpointRow& values);

class LandscapeCheckpoint {
 public:
  using RowVisitor = std::function<void(std::size_t sweep, std::size_t row, CheckpointRow&& values)>;
  // Resumes `path` when it holds rows of this run (cut back to its good rows, each handed to
  // `resumed_row` in order, none kept here), or starts it afresh. Throws InputError for a link
  // or a non-file there.
  LandscapeCheckpoint(const std::string& path, const CheckpointShape& shape, const RowVisitor& resumed_row);
  const std::string& path() const { return path_; }
  const std::vector<std::size_t>& rows_resumed() const { return rows_resumed_; }  // per sweep, from row 0
  // Appends one row's record with a single write (a kill leaves at most one partial record).
  void append(std::size_t sweep, std::size_t row, const CheckpointRow& values);
  void remove() { file_.remove(); }  // the run is finished

 private:
  std::string path_;
  std::vector<std::size_t> rows_resumed_;
  CheckpointFile file_;
};

}  // namespace liraco
