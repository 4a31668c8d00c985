#include "hazsim/core/parallel_tasks.hpp"

#include <exception>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hazsim {
namespace {

void run_as_taskloop(std::size_t count, const std::function<void(std::size_t)>& body,
                     std::vector<std::exception_ptr>& failures) {
#pragma omp taskloop grainsize(1) shared(body, failures)
  for (std::size_t i = 0; i < count; ++i) {
    try {
      body(i);
    } catch (...) {
      failures[i] = std::current_exception(); // must not leave the task
    }
  }
}

} // namespace

void run_tasks(std::size_t count, const std::function<void(std::size_t)>& body) {
  std::vector<std::exception_ptr> failures(count);
#ifdef _OPENMP
  if (omp_get_level() > 0) {
    run_as_taskloop(count, body, failures);
  } else {
#pragma omp parallel
#pragma omp single
    run_as_taskloop(count, body, failures);
  }
#else
  run_as_taskloop(count, body, failures);
#endif
  for (const std::exception_ptr& failure : failures) {
    if (failure) {
      std::rethrow_exception(failure);
    }
  }
}

} // namespace hazsim
