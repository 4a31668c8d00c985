#ifdef HAZSIM_HAVE_MPI
#include "hazsim/distributed/mpi_job.hpp"

#include "hazsim/core/error.hpp"

#include <fmt/format.h>
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <stdexcept>
#include <thread>

namespace hazsim {

MpiJob::MpiJob(int& argc, char**& argv) {
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw std::runtime_error("this MPI gives no MPI_THREAD_FUNNELED, which hazsim needs (OpenMP threads in each rank)");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiJob::~MpiJob() {
  if (rank_ == 0) {
    end_job();
  }
  MPI_Finalize();
}

void MpiJob::end_job() {
  if (rank_ != 0 || ended_) {
    return;
  }
  ended_ = true;
  for (int rank = 1; rank < size_; ++rank) {
    send(rank, MessageTag::shutdown);
  }
}

void MpiJob::send(int to, MessageTag tag, std::span<const std::byte> bytes) const {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) {
    throw UsageError(fmt::format("a message of {} bytes between MPI ranks is more than MPI sends at once (2 GiB): "
                                 "give a smaller --block-runs",
                                 bytes.size()));
  }
  // MPI's C API takes a non-const buffer for historical reasons; it only reads it.
  MPI_Send(const_cast<std::byte*>(bytes.data()), static_cast<int>(bytes.size()), MPI_BYTE, to,
           static_cast<int>(tag), MPI_COMM_WORLD);
}

std::optional<MpiJob::Message> MpiJob::poll() const {
  int arrived = 0;
  MPI_Status status;
  MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status);
  if (arrived == 0) {
    return std::nullopt;
  }
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  Message message{status.MPI_SOURCE, static_cast<MessageTag>(status.MPI_TAG), std::vector<std::byte>(count)};
  MPI_Recv(message.bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return message;
}

MpiJob::Message MpiJob::wait(const std::function<void()>& between) const {
  PollBackoff backoff;
  while (true) {
    if (between) {
      between();
    }
    if (std::optional<Message> message = poll()) {
      return std::move(*message);
    }
    backoff.sleep();
  }
}

void PollBackoff::sleep() {
  std::this_thread::sleep_for(std::chrono::microseconds(pause_us_));
  pause_us_ = std::min(pause_us_ * 2, 1000L);
}

} // namespace hazsim
#endif
