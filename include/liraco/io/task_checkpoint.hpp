#pragma once
// The checkpoint of a run of farmed tasks (trials, a study's trials: OUT.partial): a header with
// the run's digest, then one record per finished task in the order the tasks finished -- its
// section (which batch of tasks, e.g. a study's world), its task id, its result and a checksum.
// Reading stops at the first record that is cut short or whose checksum fails, so a file cut
// mid-write or tampered with resumes from the records before it; a task recorded twice keeps
// its first result. Opened without following links.
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "liraco/io/checkpoint_file.hpp"

namespace liraco {

using TaskResults = std::map<std::pair<std::size_t, std::size_t>, std::vector<double>>;  // (section, task)

struct TaskCheckpointContents {
  bool same_run = false;  // the header is whole and its digest matches
  TaskResults results;
  std::size_t good_bytes = 0;  // the header and the good records
};

// Never throws: bytes of any kind give the good records they hold (none for a foreign file).
TaskCheckpointContents parse_task_checkpoint(const std::vector<std::uint8_t>& bytes, std::uint64_t digest);
std::vector<std::uint8_t> encode_task_checkpoint_header(std::uint64_t digest);
std::vector<std::uint8_t> encode_task_record(std::size_t section, std::size_t task, const std::vector<double>& result);

class TaskCheckpoint {
 public:
  // Resumes `path` when it holds records of the run `digest` names, or starts it afresh.
  // Throws InputError for a link or a non-file there.
  TaskCheckpoint(const std::string& path, std::uint64_t digest);
  const std::string& path() const { return path_; }
  // The results of `section` found in the file when it was opened (task -> result).
  std::map<std::size_t, std::vector<double>> resumed(std::size_t section) const;
  std::size_t resumed_count() const { return resumed_.size(); }
  void append(std::size_t section, std::size_t task, const std::vector<double>& result);
  void remove() { file_.remove(); }  // the run's output is written

 private:
  std::string path_;
  TaskResults resumed_;
  CheckpointFile file_;
};

}  // namespace liraco
