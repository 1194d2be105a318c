#pragma once
// Independent tasks handed out to workers: here one process (SerialTaskFarm), or MPI ranks
// (the CLI's MPI farm, docs/scale-out.md). A task's result is a vector of doubles, computed the
// same wherever it runs, so what the root collects does not depend on the number of workers.
#include <cstddef>
#include <functional>
#include <vector>

namespace liraco {

using TaskBody = std::function<std::vector<double>(std::size_t task)>;
using TaskSink = std::function<void(std::size_t task, std::vector<double>&& result)>;

class TaskFarm {
 public:
  virtual ~TaskFarm() = default;
  // The root receives every result and is the only process that writes outputs.
  virtual bool is_root() const = 0;
  virtual int processes() const = 0;
  // On the root: runs `tasks` (ids given to `body`) on every process and calls `sink` once per
  // task, on the calling thread, in the order results arrive. Elsewhere: runs what the root
  // hands out until it is done; `tasks` and `sink` are not used.
  virtual void run(const std::vector<std::size_t>& tasks, const TaskBody& body, const TaskSink& sink) const = 0;
  // The root's `values` on every process.
  virtual void broadcast(std::vector<double>& values) const = 0;
};

// One process: every task in order, on the calling thread.
class SerialTaskFarm final : public TaskFarm {
 public:
  bool is_root() const override { return true; }
  int processes() const override { return 1; }
  void run(const std::vector<std::size_t>& tasks, const TaskBody& body, const TaskSink& sink) const override;
  void broadcast(std::vector<double>&) const override {}
};

const TaskFarm& serial_task_farm();

// Tasks 0..count-1 run on the farm; every process gets every result, in task order. `done`
// (on the root) after each result: how many have come back.
std::vector<std::vector<double>> map_tasks(const TaskFarm& farm, std::size_t count, const TaskBody& body,
                                           const std::function<void(std::size_t done)>& done = {});

}  // namespace liraco
