#include "liraco/util/task_farm.hpp"

#include <numeric>
#include <stdexcept>

namespace liraco {

void SerialTaskFarm::run(const std::vector<std::size_t>& tasks, const TaskBody& body, const TaskSink& sink) const {
  for (std::size_t task : tasks) sink(task, body(task));
}

const TaskFarm& serial_task_farm() {
  static const SerialTaskFarm farm;
  return farm;
}

std::vector<std::vector<double>> map_tasks(const TaskFarm& farm, std::size_t count, const TaskBody& body,
                                           const std::function<void(std::size_t done)>& done) {
  std::vector<std::vector<double>> results(count);
  std::vector<std::size_t> tasks(count);
  std::iota(tasks.begin(), tasks.end(), std::size_t{0});
  std::size_t received = 0;
  farm.run(tasks, body, [&](std::size_t task, std::vector<double>&& result) {
    results.at(task) = std::move(result);
    if (done) done(++received);
  });
  if (farm.processes() == 1) return results;
  // One message: each result's length, then the results one after another.
  std::vector<double> packed;
  if (farm.is_root()) {
    for (const auto& result : results) packed.push_back(static_cast<double>(result.size()));
    for (const auto& result : results) packed.insert(packed.end(), result.begin(), result.end());
  }
  farm.broadcast(packed);
  if (packed.size() < count) throw std::runtime_error("task results: the root's broadcast is short");
  std::size_t at = count;
  for (std::size_t t = 0; t < count; ++t) {
    const auto length = static_cast<std::size_t>(packed[t]);
    if (at + length > packed.size()) throw std::runtime_error("task results: the root's broadcast is short");
    results[t].assign(packed.begin() + static_cast<std::ptrdiff_t>(at), packed.begin() + static_cast<std::ptrdiff_t>(at + length));
    at += length;
  }
  return results;
}

}  // namespace liraco
