#include "liraco/io/task_checkpoint.hpp"


namespace liraco {
namespace {

constexpr char kMagic[9] = "LIRACOTK";
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kRecordOverheadBytes = 4 + 8 + 4 + 8;  // section, task, length, checksum
// A task's result is a handful of doubles; a length beyond this is a damaged record.
constexpr std::uint64_t kMaxResultValues = 1u << 20;

}  // namespace

std::vector<std::uint8_t> encode_task_checkpoint_header(std::uint64_t digest) {
  return encode_checkpoint_header(kMagic, kVersion, digest);
}

std::vector<std::uint8_t> encode_task_record(std::size_t section, std::size_t task, const std::vector<double>& result) {
  std::vector<std::uint8_t> out;
  out.reserve(kRecordOverheadBytes + 8 * result.size());
  put_checkpoint_field(out, section, 4);
  put_checkpoint_field(out, task, 8);
  put_checkpoint_field(out, result.size(), 4);
  for (double v : result) put_checkpoint_double(out, v);
  put_checkpoint_checksum(out);
  return out;
}

namespace {

TaskCheckpointContents read_task_checkpoint(CheckpointSource& source, std::uint64_t digest) {
  TaskCheckpointContents contents;
  std::vector<std::uint8_t> header;
  if (!source.read_exactly(header, kCheckpointHeaderBytes) || header != encode_task_checkpoint_header(digest)) return contents;
  contents.same_run = true;
  contents.good_bytes = kCheckpointHeaderBytes;
  std::vector<std::uint8_t> record, rest;
  while (source.read_exactly(record, kRecordOverheadBytes - 8)) {
    const std::uint64_t length = get_checkpoint_field(record.data() + 12, 4);
    if (length > kMaxResultValues || !source.read_exactly(rest, 8 * static_cast<std::size_t>(length) + 8)) break;
    record.insert(record.end(), rest.begin(), rest.end());
    const std::size_t values_end = record.size() - 8;
    if (get_checkpoint_field(record.data() + values_end, 8) != checkpoint_checksum(record.data(), values_end)) break;
    std::vector<double> result(static_cast<std::size_t>(length));
    for (std::size_t i = 0; i < result.size(); ++i) result[i] = get_checkpoint_double(record.data() + 16 + 8 * i);
    contents.results.emplace(std::make_pair(static_cast<std::size_t>(get_checkpoint_field(record.data(), 4)),
                                            static_cast<std::size_t>(get_checkpoint_field(record.data() + 4, 8))),
                             std::move(result));
    contents.good_bytes += record.size();
  }
  return contents;
}

}  // namespace

TaskCheckpointContents parse_task_checkpoint(const std::vector<std::uint8_t>& bytes, std::uint64_t digest) {
  BytesSource source(bytes);
  return read_task_checkpoint(source, digest);
}

TaskCheckpoint::TaskCheckpoint(const std::string& path, std::uint64_t digest)
    : path_(path), file_(path, encode_task_checkpoint_header(digest), [&](CheckpointSource& source) {
        TaskCheckpointContents contents = read_task_checkpoint(source, digest);
        resumed_ = std::move(contents.results);
        return contents.same_run ? contents.good_bytes : std::size_t{0};
      }) {}

std::map<std::size_t, std::vector<double>> TaskCheckpoint::resumed(std::size_t section) const {
  std::map<std::size_t, std::vector<double>> out;
  for (auto it = resumed_.lower_bound({section, 0}); it != resumed_.end() && it->first.first == section; ++it)
    out.emplace(it->first.second, it->second);
  return out;
}

void TaskCheckpoint::append(std::size_t section, std::size_t task, const std::vector<double>& result) {
  file_.append(encode_task_record(section, task, result));
}

}  // namespace liraco
