#include "liraco/io/landscape_checkpoint.hpp"

#include <algorithm>

namespace liraco {
namespace {

constexpr char kMagic[9] = "LIRACOCK";
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kRecordOverheadBytes = 4 + 8 + 4 + 8;  // sweep, row, length, checksum
constexpr std::size_t kBytesPerSample = 4 * 8;

// The record of (sweep, row) at `p` with `available` bytes, if it is whole and good.
bool parse_record(const std::uint8_t* p, std::size_t available, std::size_t sweep, std::size_t row,
                  std::size_t length, CheckpointRow& out) {
  const std::size_t bytes = kRecordOverheadBytes + kBytesPerSample * length;
  if (available < bytes) return false;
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

CheckpointContents parse_landscape_checkpoint(const std::vector<std::uint8_t>& bytes, const CheckpointShape& shape) {
  CheckpointContents contents;
  const std::vector<std::uint8_t> header = encode_checkpoint_header(shape.digest);
  if (bytes.size() < kCheckpointHeaderBytes || !std::equal(header.begin(), header.end(), bytes.begin())) return contents;
  contents.same_run = true;
  contents.rows.resize(shape.rows_per_sweep.size());
  std::size_t offset = kCheckpointHeaderBytes;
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

LandscapeCheckpoint::LandscapeCheckpoint(const std::string& path, const CheckpointShape& shape,
                                         CheckpointContents& resumed)
    : file_(path, encode_checkpoint_header(shape.digest), [&](const std::vector<std::uint8_t>& bytes) {
        resumed = parse_landscape_checkpoint(bytes, shape);
        return resumed.same_run ? resumed.good_bytes : std::size_t{0};
      }) {}

void LandscapeCheckpoint::append(std::size_t sweep, std::size_t row, const CheckpointRow& values) {
  file_.append(encode_checkpoint_row(sweep, row, values));
}

}  // namespace liraco
