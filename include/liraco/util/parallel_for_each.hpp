#pragma once
// body(i) for every i in [0, n), one index a task over OpenMP threads (threads <= 0: OpenMP's
// default). An exception must not leave a parallel region, so each index's is kept and the
// first, by index, rethrown once all have run.
#include <omp.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <vector>

namespace liraco {

template <typename Body>
void parallel_for_each(std::size_t n, int threads, const Body& body) {
  std::vector<std::exception_ptr> errors(n);
  const int team = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(team)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
    try {
      body(static_cast<std::size_t>(i));
    } catch (...) {
      errors[static_cast<std::size_t>(i)] = std::current_exception();
    }
  }
  for (const std::exception_ptr& error : errors)
    if (error) std::rethrow_exception(error);
}

}  // namespace liraco
