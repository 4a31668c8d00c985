#ifdef HAZSIM_HAVE_MPI
#include "hazsim/distributed/mpi_sweep_runner.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/fault_injection.hpp"
#include "hazsim/distributed/block_simulation.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hazsim {

namespace {

int threads_here() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

// Rank 0's own share of the blocks, simulated on a thread of its own. That thread is not an
// OpenMP thread: it would start with OMP_NUM_THREADS, not with what --threads set on the main
// thread, so it is given the main thread's count.
class LocalShare {
public:
  LocalShare(BlockScheduler& scheduler, const Experiment& experiment, const PlannerRegistry& registry)
      : thread_([&scheduler, &experiment, &registry, threads = threads_here()] {
#ifdef _OPENMP
          omp_set_num_threads(threads);
#endif
          while (const std::optional<BlockRange> range = scheduler.take(true)) {
            try {
              scheduler.deliver(simulate_block(experiment, registry, range->first_run, range->runs));
            } catch (...) { // named as the other ranks' failures are
              scheduler.fail(range->first_run,
                             failure_from_rank(describe_failure(0, range->first_run, std::current_exception()), 0));
            }
          }
        }) {}
  ~LocalShare() { thread_.join(); }
  LocalShare(const LocalShare&) = delete;
  LocalShare& operator=(const LocalShare&) = delete;

private:
  std::thread thread_;
};

} // namespace

MpiSweepRunner::MpiSweepRunner(const MpiJob& job) : job_(job) {
  if (job.rank() != 0) {
    throw std::logic_error("MpiSweepRunner runs on rank 0; the other ranks serve_blocks");
  }
}

SweepOutcome MpiSweepRunner::run(const Experiment& experiment, const PlannerRegistry& registry,
                                 const SweepOptions& options) {
  const int ranks = job_.size();
  // Two blocks per rank may be out or waiting: every rank has one to simulate while the one
  // before it is still out elsewhere.
  BlockScheduler scheduler(experiment, options, 2 * static_cast<std::uint64_t>(ranks));
  TaskMessage task{++sweeps_, experiment.scenario().file.string(), sweep_inputs_key(experiment), {}};
  std::vector<bool> busy(static_cast<std::size_t>(ranks), false);
  std::vector<std::uint32_t> threads(static_cast<std::size_t>(ranks), 0);
  threads[0] = static_cast<std::uint32_t>(threads_here());
  const auto give_work = [&] {
    for (int rank = 1; rank < ranks; ++rank) {
      if (!busy[rank]) {
        if (const std::optional<BlockRange> range = scheduler.take(false)) {
          task.range = *range;
          job_.send(rank, MessageTag::task, encode(task));
          busy[rank] = true;
        }
      }
    }
  };
  // Every message from a rank with a block out is read, even when rank 0 fails meanwhile: a rank
  // left blocked in sending its block could not hear that the job is over.
  const auto receive = [&](MpiJob::Message message) {
    switch (message.tag) {
    case MessageTag::block: {
      BlockMessage block = decode_block(message.bytes);
      busy[message.source] = false;
      threads[message.source] = block.threads;
      scheduler.deliver(std::move(block.block));
      break;
    }
    case MessageTag::failure: {
      const FailureMessage failure = decode_failure(message.bytes);
      busy[message.source] = false;
      scheduler.fail(failure.first_run, failure_from_rank(failure, message.source));
      break;
    }
    case MessageTag::stop:
      scheduler.request_stop();
      break;
    default:
      throw std::logic_error(fmt::format("rank 0 got an unexpected message (tag {}) from rank {}",
                                         static_cast<int>(message.tag), message.source));
    }
  };
  {
    const LocalShare local(scheduler, experiment, registry);
    PollBackoff backoff;
    try {
      give_work();
      while (!scheduler.settled()) {
        if (options.stop_requested != nullptr && options.stop_requested->load()) {
          scheduler.request_stop();
        }
        if (std::optional<MpiJob::Message> message = job_.poll()) {
          receive(std::move(*message));
          backoff.reset();
        } else {
          backoff.sleep();
        }
        give_work(); // also when rank 0's own block freed the window
      }
    } catch (...) {
      scheduler.request_stop();
      while (std::find(busy.begin(), busy.end(), true) != busy.end()) {
        MpiJob::Message message = job_.wait();
        if (message.tag == MessageTag::block || message.tag == MessageTag::failure) {
          busy[message.source] = false;
        }
      }
      throw;
    }
  }
  std::uint32_t total_threads = 0;
  for (const std::uint32_t t : threads) {
    total_threads += t;
  }
  SweepOutcome outcome = scheduler.outcome(static_cast<int>(total_threads));
  outcome.ranks = ranks;
  return outcome;
}

void serve_blocks(const MpiJob& job, const SweepResolver& resolve, const std::atomic<bool>* stop_requested) {
  bool stop_passed_on = false;
  const auto pass_on_stop = [&] {
    if (!stop_passed_on && stop_requested != nullptr && stop_requested->load()) {
      job.send(0, MessageTag::stop);
      stop_passed_on = true;
    }
  };
  // The inputs key of the last experiment resolved (resolvers load a scenario file once).
  const Experiment* keyed = nullptr;
  std::string keyed_file, key;
  const std::string kill_point = fmt::format("rank{}-block", job.rank());
  std::uint64_t blocks_simulated = 0;
  while (true) {
    const MpiJob::Message message = job.wait(pass_on_stop);
    if (message.tag == MessageTag::shutdown) {
      return;
    }
    if (message.tag != MessageTag::task) {
      throw std::logic_error(fmt::format("rank {} got an unexpected message (tag {})", job.rank(),
                                         static_cast<int>(message.tag)));
    }
    const TaskMessage task = decode_task(message.bytes);
    try {
      const ResolvedSweep sweep = resolve(task.scenario_file);
      if (keyed != &sweep.experiment || keyed_file != task.scenario_file) {
        key = sweep_inputs_key(sweep.experiment);
        keyed = &sweep.experiment;
        keyed_file = task.scenario_file;
      }
      if (key != task.inputs_key) {
        throw UsageError(fmt::format("its inputs differ from rank 0's for {} (inputs key {}… here, {}… there): every "
                                     "rank must read the same scenario, map, dataset and caches, with the same hazsim",
                                     task.scenario_file, key.substr(0, 12), task.inputs_key.substr(0, 12)));
      }
      BlockMessage block{task.sweep, static_cast<std::uint32_t>(threads_here()),
                         simulate_block(sweep.experiment, sweep.registry, task.range.first_run, task.range.runs)};
      crash_at_kill_point(kill_point, blocks_simulated++); // "rank<R>-block:<k>": its k-th block, not sent
      job.send(0, MessageTag::block, encode(block));
    } catch (...) {
      job.send(0, MessageTag::failure, encode(describe_failure(task.sweep, task.range.first_run, std::current_exception())));
    }
    pass_on_stop();
  }
}

} // namespace hazsim
#endif
