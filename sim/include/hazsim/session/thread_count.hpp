#pragma once
//! \file thread_count.hpp
//! How many OpenMP threads a front end's call runs on: the number asked for (`--threads`, the
//! Python `threads=`) for as long as the call lasts, then what it was. Nothing asked: OpenMP's own
//! (OMP_NUM_THREADS, else every core). Results never depend on it.

#include <optional>

namespace hazsim {

class ScopedThreadCount {
public:
  //! UsageError for fewer than one thread.
  explicit ScopedThreadCount(std::optional<int> threads);
  ~ScopedThreadCount();
  ScopedThreadCount(const ScopedThreadCount&) = delete;
  ScopedThreadCount& operator=(const ScopedThreadCount&) = delete;

private:
  int previous_ = 1;
};

} // namespace hazsim
