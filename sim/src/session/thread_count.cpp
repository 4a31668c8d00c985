#include "hazsim/session/thread_count.hpp"

#include "hazsim/core/error.hpp"

#include <fmt/format.h>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hazsim {

ScopedThreadCount::ScopedThreadCount(std::optional<int> threads) {
  if (threads && *threads < 1) {
    throw UsageError(fmt::format("threads = {}: it must be at least 1", *threads));
  }
#ifdef _OPENMP
  previous_ = omp_get_max_threads();
  if (threads) {
    omp_set_num_threads(*threads);
  }
#endif
}

ScopedThreadCount::~ScopedThreadCount() {
#ifdef _OPENMP
  omp_set_num_threads(previous_);
#endif
}

} // namespace hazsim
