#pragma once
//! \file write_behind_sink.hpp
//! A sweep sink that writes behind the simulation: each block is copied and handed to one writer
//! thread, which passes it to the wrapped sink (the journal: HDF5, fsync, rename), while the
//! OpenMP team simulates the next block. The fsyncs of the journal then no longer stall the team
//! in the sweep's serial section. At most one block waits, so memory stays O(block); blocks reach
//! the wrapped sink in order, from one thread at a time (HDF5 is not thread-safe, and nothing
//! else uses it during a sweep). A crash at any moment leaves the wrapped sink with a prefix of
//! whole blocks, as without write-behind.

#include "hazsim/engine/owned_run_block.hpp"
#include "hazsim/engine/sweep.hpp"

#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace hazsim {

class WriteBehindSink final : public SweepSink {
public:
  explicit WriteBehindSink(SweepSink& inner);
  //! Waits for the writer (without rethrowing: call finish() to see its error).
  ~WriteBehindSink() override;
  WriteBehindSink(const WriteBehindSink&) = delete;
  WriteBehindSink& operator=(const WriteBehindSink&) = delete;

  //! Copies the block and queues it, after the previous one is written; rethrows an earlier
  //! failure of the writer.
  void write_block(const RunBlock& block) override;
  //! Waits until every queued block is with the wrapped sink; rethrows the writer's failure.
  void finish();

private:
  void write_loop();
  void wait_until_idle(std::unique_lock<std::mutex>& lock);

  SweepSink& inner_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<OwnedRunBlock> pending_; // queued, not yet taken by the writer
  bool busy_ = false;                 // the writer holds a block
  bool closing_ = false;
  std::exception_ptr failure_;
  std::thread writer_; // last: started once everything above exists
};

} // namespace hazsim
