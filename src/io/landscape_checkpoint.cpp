#include "liraco/io/landscape_checkpoint.hpp"

#include <algorithm>

namespace liraco {
namespace {

constexpr char kMagic[9] = "LIRACOCK";
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kRecordOverheadBytes = 4 + 8 + 4 + 8;  // sweep, row, length, checksum
constexpr std::size_t kBytesPerSample = 4 * 8;

// The record at `p` (its length known good) into `out`, if it is (sweep, row) of `length` and
// its checksum holds.
bool parse_record(const std::uint8_t* p, std::size_t sweep, std::size_t row, std::size_t length, CheckpointRow& out) {
  const std::size_t bytes = kRecordOverheadBytes + kBytesPerSample * length;
  if (get_checkpoint_field(p, 4) != sweep || get_checkpoint_field(p + 4, 8) != row || get_checkpoint_field(p + 12, 4) != length)
    return false;
  if (get_checkpoint_field(p + bytes - 8, 8) != checkpoint_checksum(p, bytes - 8)) return false;
  const std::uint8_t* values = p + 16;
  out.phi.resize(length);
  out.normalised.resize(length);
  out.objective.resize(length);
  out.contained_points.resize(length);
  for (std::size_t i = 0; i < length; ++i) {
    out.phi[i] = get_checkpoint_double(values + 8 * i);
    out.normalised[i] = get_checkpoint_double(values + 8 * (length + i));
    out.objective[i] = get_checkpoint_double(values + 8 * (2 * length + i));
    out.contained_points[i] = static_cast<std::int64_t>(get_checkpoint_field(values + 8 * (3 * length + i), 8));
  }
  return true;
}

}  // namespace

std::vector<std::uint8_t> encode_checkpoint_header(std::uint64_t digest) {
  return encode_checkpoint_header(kMagic, kVersion, digest);
}

std::vector<std::uint8_t> encode_checkpoint_row(std::size_t sweep, std::size_t row, const CheckpointRow& values) {
  const std::size_t length = values.phi.size();
  std::vector<std::uint8_t> out;
  out.reserve(kRecordOverheadBytes + kBytesPerSample * length);
  put_checkpoint_field(out, sweep, 4);
  put_checkpoint_field(out, row, 8);
  put_checkpoint_field(out, length, 4);
  for (double v : values.phi) put_checkpoint_double(out, v);
  for (double v : values.normalised) put_checkpoint_double(out, v);
  for (double v : values.objective) put_checkpoint_double(out, v);
  for (std::int64_t v : values.contained_points) put_checkpoint_field(out, static_cast<std::uint64_t>(v), 8);
  put_checkpoint_checksum(out);
  return out;
}

LandscapeCheckpointReader::LandscapeCheckpointReader(CheckpointSource& source, const CheckpointShape& shape)
    : source_(source), shape_(shape) {
  same_run_ = source_.read_exactly(record_, kCheckpointHeaderBytes) && record_ == encode_checkpoint_header(shape.digest);
  good_bytes_ = same_run_ ? kCheckpointHeaderBytes : 0;
}

bool LandscapeCheckpointReader::next(std::size_t& sweep, std::size_t& row, CheckpointRow& values) {
  if (!same_run_) return false;
  while (sweep_ < shape_.rows_per_sweep.size() && row_ >= shape_.rows_per_sweep[sweep_]) {
    ++sweep_;
    row_ = 0;
  }
  if (sweep_ >= shape_.rows_per_sweep.size()) return false;
  const std::size_t length = shape_.row_length[sweep_];
  if (!source_.read_exactly(record_, kRecordOverheadBytes + kBytesPerSample * length) ||
      !parse_record(record_.data(), sweep_, row_, length, values)) {
    same_run_ = false;  // nothing after a bad record counts
    return false;
  }
  good_bytes_ += record_.size();
  sweep = sweep_;
  row = row_++;
  return true;
}

CheckpointContents parse_landscape_checkpoint(const std::vector<std::uint8_t>& bytes, const CheckpointShape& shape) {
  BytesSource source(bytes);
  LandscapeCheckpointReader reader(source, shape);
  CheckpointContents contents;
  if (!reader.same_run()) return contents;
  contents.same_run = true;
  contents.rows.resize(shape.rows_per_sweep.size());
  std::size_t sweep = 0, row = 0;
  for (CheckpointRow values; reader.next(sweep, row, values);) contents.rows[sweep].push_back(values);
  contents.good_bytes = reader.good_bytes();
  return contents;
}

LandscapeCheckpoint::LandscapeCheckpoint(const std::string& path, const CheckpointShape& shape, const RowVisitor& resumed_row)
    : path_(path), file_(path, encode_checkpoint_header(shape.digest), [&](CheckpointSource& source) {
        LandscapeCheckpointReader reader(source, shape);
        if (!reader.same_run()) return std::size_t{0};
        rows_resumed_.assign(shape.rows_per_sweep.size(), 0);
        std::size_t sweep = 0, row = 0;
        for (CheckpointRow values; reader.next(sweep, row, values);) {
          ++rows_resumed_[sweep];
          resumed_row(sweep, row, std::move(values));
        }
        return reader.good_bytes();
      }) {}

void LandscapeCheckpoint::append(std::size_t sweep, std::size_t row, const CheckpointRow& values) {
  file_.append(encode_checkpoint_row(sweep, row, values));
}

}  // namespace liraco
