#pragma once
//! \file mpi_job.hpp
//! This process as one rank of an MPI job: MPI set up for as long as the object lives, and the
//! messages of block_messages.hpp sent and received. Only the main thread calls MPI
//! (MPI_THREAD_FUNNELED); OpenMP threads inside each rank are untouched. A rank that waits for a
//! message sleeps between polls (10 µs, doubling to 1 ms) instead of spinning in MPI_Recv, so an
//! idle rank leaves its cores to the ones that compute — which matters when ranks share a node,
//! and on this project's 2-core test machine.
//!
//! Built only when CMake finds MPI (HAZSIM_HAVE_MPI).

#include "hazsim/distributed/block_messages.hpp"

#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <vector>

namespace hazsim {

class MpiJob {
public:
  //! MPI_Init_thread; std::runtime_error when MPI cannot give MPI_THREAD_FUNNELED.
  MpiJob(int& argc, char**& argv);
  //! On rank 0, first sends every other rank shutdown (unless end_job() did); then MPI_Finalize.
  ~MpiJob();
  MpiJob(const MpiJob&) = delete;
  MpiJob& operator=(const MpiJob&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  struct Message {
    int source = 0;
    MessageTag tag = MessageTag::shutdown;
    std::vector<std::byte> bytes;
  };

  //! Sends `bytes` to rank `to` (a UsageError when they exceed one MPI message, 2 GiB).
  void send(int to, MessageTag tag, std::span<const std::byte> bytes = {}) const;
  //! The next message that has arrived for this rank, if any.
  std::optional<Message> poll() const;
  //! Waits for the next message; `between` runs before every poll (to notice a stop request).
  Message wait(const std::function<void()>& between = {}) const;
  //! Rank 0: tells every other rank that the job is over (once).
  void end_job();

private:
  int rank_ = 0;
  int size_ = 1;
  bool ended_ = false;
};

//! Sleeps between polls for a message: 10 µs at first, doubling to 1 ms while nothing comes.
class PollBackoff {
public:
  void sleep();
  void reset() { pause_us_ = 10; }

private:
  long pause_us_ = 10;
};

} // namespace hazsim
