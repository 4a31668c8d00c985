#ifdef HAZSIM_HAVE_MPI
#include "hazsim/distributed/mpi_sweep_runner.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/fault_injection.hpp"
#include "hazsim/core/resource_usage.hpp"
#include "hazsim/distributed/block_simulation.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <functional>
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

// Rank 0's own share of the blocks, on a thread of its own until no block goes out any more. That
// thread is not an OpenMP thread: it would start with OMP_NUM_THREADS, not with what --threads set
// on the main thread, so it is given the main thread's count.
void simulate_rank_zero_share(BlockScheduler& scheduler, const Experiment& experiment,
                              const PlannerRegistry& registry, const SweepOptions& options,
                              const std::string& inputs_key, int threads) {
#ifdef _OPENMP
  omp_set_num_threads(threads);
#else
  (void)threads;
#endif
  while (const std::optional<BlockRange> range = scheduler.take(true)) {
    try {
      std::optional<FinishedBlock> block = simulate_and_keep_block(experiment, registry, *range, options.shard_directory,
                                                                   inputs_key, options.stop_requested);
      if (block) {
        scheduler.deliver(std::move(*block));
      } else {
        scheduler.drop();
      }
    } catch (...) { // named as the other ranks' failures are
      scheduler.fail(range->first_run,
                     failure_from_rank(describe_failure(0, range->first_run, std::current_exception()), 0));
    }
  }
}

// Rank 0's main thread during one sweep: tasks out to the ranks that are free, their answers in.
class RankZeroLoop {
public:
  RankZeroLoop(const MpiJob& job, BlockScheduler& scheduler, TaskMessage task)
      : job_(job), scheduler_(scheduler), task_(std::move(task)), out_(static_cast<std::size_t>(job.size()), 0),
        threads_(static_cast<std::size_t>(job.size()), 0) {
    threads_[0] = static_cast<std::uint32_t>(threads_here());
  }

  // Until every block is back and none will go out any more. (The scheduler reads the sweep's
  // stop request itself.)
  void run() {
    PollBackoff backoff;
    try {
      give_work();
      while (!scheduler_.settled()) {
        if (std::optional<MpiJob::Message> message = job_.poll()) {
          // The CPU of answering (not of polling between messages, which follows the wall time).
          const double began = thread_cpu_seconds();
          receive(std::move(*message));
          give_work();
          answering_cpu_ += thread_cpu_seconds() - began;
          backoff.reset();
        } else {
          backoff.sleep();
          give_work(); // when rank 0's own block freed the window
        }
      }
    } catch (...) {
      drain();
      throw;
    }
  }

  // The other ranks' first blocks, given before rank 0 starts on its own share: every rank has
  // work from the start, whatever the speed of rank 0's threads (so a rank's first kTasksAhead
  // blocks are known, which the fault points of the MPI tests rely on).
  void give_first_work() {
    try {
      give_work();
    } catch (...) {
      drain();
      throw;
    }
  }

  //! The CPU time spent answering messages (decoding, delivering, sending the next tasks).
  double answering_cpu() const { return answering_cpu_; }

  // The threads that simulated, over every rank that sent a block.
  int threads() const {
    std::uint32_t total = 0;
    for (const std::uint32_t t : threads_) {
      total += t;
    }
    return static_cast<int>(total);
  }

private:
  // Each rank holds up to kTasksAhead blocks: the one it simulates and the next, already in its
  // queue when it sends the first back, so it never waits for rank 0 to answer.
  void give_work() {
    for (int rank = 1; rank < job_.size(); ++rank) {
      while (out_[rank] < kTasksAhead) {
        const std::optional<BlockRange> range = scheduler_.take(false);
        if (!range) {
          return;
        }
        task_.range = *range;
        job_.send(rank, MessageTag::task, encode(task_));
        ++out_[rank];
      }
    }
  }

  void receive(MpiJob::Message message) {
    switch (message.tag) {
    case MessageTag::block: {
      BlockMessage block = decode_block(message.bytes);
      --out_[message.source];
      threads_[message.source] = block.threads;
      scheduler_.deliver(std::move(block.block));
      break;
    }
    case MessageTag::failure: {
      const FailureMessage failure = decode_failure(message.bytes);
      --out_[message.source];
      scheduler_.fail(failure.first_run, failure_from_rank(failure, message.source));
      break;
    }
    case MessageTag::dropped:
      --out_[message.source];
      (void)decode_dropped(message.bytes); // checked whole; which block it was changes nothing here
      scheduler_.drop();
      break;
    case MessageTag::stop:
      scheduler_.request_stop();
      break;
    default:
      throw std::logic_error(fmt::format("rank 0 got an unexpected message (tag {}) from rank {}",
                                         static_cast<int>(message.tag), message.source));
    }
  }

  // When rank 0 itself fails mid-sweep: the answer of every rank with a block out is still read,
  // for a rank left blocked in sending its block could not hear that the job is over.
  void drain() {
    scheduler_.abandon();
    while (std::any_of(out_.begin(), out_.end(), [](int out) { return out > 0; })) {
      const MpiJob::Message message = job_.wait();
      if (message.tag == MessageTag::block || message.tag == MessageTag::failure || message.tag == MessageTag::dropped) {
        --out_[message.source];
      }
    }
  }

  const MpiJob& job_;
  BlockScheduler& scheduler_;
  TaskMessage task_;
  static constexpr int kTasksAhead = 2;
  std::vector<int> out_;               // per rank: the blocks out there
  std::vector<std::uint32_t> threads_; // per rank: the threads it simulated with
  double answering_cpu_ = 0;
};

} // namespace

MpiSweepRunner::MpiSweepRunner(const MpiJob& job) : job_(job) {
  if (job.rank() != 0) {
    throw std::logic_error("MpiSweepRunner runs on rank 0; the other ranks serve_blocks");
  }
}

SweepOutcome MpiSweepRunner::run(const Experiment& experiment, const PlannerRegistry& registry,
                                 const SweepOptions& options) {
  // Three blocks per rank may be out or waiting: every rank holds two (RankZeroLoop::give_work)
  // while the one before them is still out elsewhere.
  BlockScheduler scheduler(experiment, options, 3 * static_cast<std::uint64_t>(job_.size()),
                           HandOff::on_a_thread_of_its_own);
  const std::string inputs_key = sweep_inputs_key(experiment);
  double hand_off_cpu = 0; // the hand-off thread's CPU time: totals, journal, progress
  RankZeroLoop loop(job_, scheduler,
                    TaskMessage{++sweeps_, experiment.scenario().file.string(), inputs_key, options.shard_directory, {}});
  loop.give_first_work();
  {
    // Both joined (jthread) before the outcome is read: rank 0's own share, and the hand-off
    // (totals, journal, progress), which then keeps neither the message loop nor the share waiting.
    const std::jthread share(simulate_rank_zero_share, std::ref(scheduler), std::cref(experiment), std::cref(registry),
                             std::cref(options), std::cref(inputs_key), threads_here());
    const std::jthread hand_off([&scheduler, &hand_off_cpu] {
      scheduler.hand_off_until_settled();
      hand_off_cpu = thread_cpu_seconds();
    });
    loop.run();
  }
  SweepOutcome outcome = scheduler.outcome(loop.threads());
  outcome.ranks = job_.size();
  outcome.coordination_cpu_seconds = loop.answering_cpu() + hand_off_cpu;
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
  const std::string fault_point = fmt::format("rank{}-block", job.rank());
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
      std::optional<FinishedBlock> simulated = simulate_and_keep_block(
          sweep.experiment, sweep.registry, task.range, task.shard_directory, task.inputs_key, stop_requested);
      if (!simulated) { // a stop: answered at once, for mpirun gives the ranks a second to exit
        job.send(0, MessageTag::dropped, encode(DroppedMessage{task.sweep, task.range.first_run}));
        pass_on_stop();
        continue;
      }
      reach_fault_point(fault_point, blocks_simulated++); // "rank<R>-block:<k>": its k-th block, kept, not sent
      job.send(0, MessageTag::block, encode(BlockMessage{task.sweep, static_cast<std::uint32_t>(threads_here()),
                                                         std::move(*simulated)}));
    } catch (...) {
      job.send(0, MessageTag::failure, encode(describe_failure(task.sweep, task.range.first_run, std::current_exception())));
    }
    pass_on_stop();
  }
}

} // namespace hazsim
#endif
