// The write-behind sink: the sweep moves on while the wrapped sink is still writing; every block
// reaches the wrapped sink whole, in order and from one thread at a time; its failure reaches the
// sweep. A writer held at a gate, not a slow one, makes the states the tests need.

#include "hazsim/results/write_behind_sink.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stdexcept>

namespace hazsim {
namespace {

// Holds the writer of one block until the test opens it; the test can wait until the writer is there.
class Gate {
public:
  void hold_at(std::uint64_t first_run) { held_run_ = first_run; }
  void pass(std::uint64_t first_run) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (first_run != held_run_) {
      return;
    }
    waiting_ = true;
    changed_.notify_all();
    changed_.wait(lock, [this] { return open_; });
  }
  void wait_until_held() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return waiting_; });
  }
  void open() {
    const std::lock_guard<std::mutex> lock(mutex_);
    open_ = true;
    changed_.notify_all();
  }

private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::uint64_t held_run_ = ~std::uint64_t{0};
  bool waiting_ = false, open_ = false;
};

// Records what it is given; optionally held at a gate, optionally failing at a block.
class RecordingSink final : public SweepSink {
public:
  Gate gate;
  std::vector<std::uint64_t> first_runs;
  std::vector<std::uint64_t> successes; // totals[0].successes of each block
  std::atomic<int> inside{0};
  int most_inside = 0;
  std::uint64_t fail_at = ~std::uint64_t{0};

  void write_block(const RunBlock& block) override {
    most_inside = std::max(most_inside, ++inside);
    gate.pass(block.first_run);
    if (block.first_run == fail_at) {
      --inside;
      throw std::runtime_error("disk full");
    }
    first_runs.push_back(block.first_run);
    successes.push_back(block.totals[0].successes);
    EXPECT_EQ(block.records.size(), block.runs * block.cells);
    --inside;
  }
};

// A block whose storage is overwritten right after the hand-off, as the sweep's buffers are.
void hand_off(SweepSink& sink, std::uint64_t first, std::vector<MissionRecord>& records, std::vector<CellTotals>& totals) {
  std::vector<VertexIndex> starts(2, 0);
  totals[0].successes = first;
  sink.write_block(RunBlock{first, 2, 3, records, starts, totals});
  totals[0].successes = 999'999; // the next block reuses the buffers
}

TEST(WriteBehindSink, EveryBlockArrivesWholeAndInOrderWhileTheSweepMovesOn) {
  RecordingSink inner;
  inner.gate.hold_at(0);
  std::vector<MissionRecord> records(6);
  std::vector<CellTotals> totals(3);
  {
    WriteBehindSink behind(inner);
    hand_off(behind, 0, records, totals); // returns while the writer is held with block 0
    inner.gate.wait_until_held();
    inner.gate.open();
    for (std::uint64_t first = 2; first < 20; first += 2) {
      hand_off(behind, first, records, totals);
    }
    behind.finish();
  }
  EXPECT_EQ(inner.first_runs, (std::vector<std::uint64_t>{0, 2, 4, 6, 8, 10, 12, 14, 16, 18}));
  EXPECT_EQ(inner.successes, inner.first_runs); // the copy, not the overwritten buffer
  EXPECT_EQ(inner.most_inside, 1);
}

TEST(WriteBehindSink, TheWrappedSinksFailureReachesTheSweep) {
  RecordingSink inner;
  inner.fail_at = 4;
  std::vector<MissionRecord> records(6);
  std::vector<CellTotals> totals(3);
  WriteBehindSink behind(inner);
  hand_off(behind, 0, records, totals);
  hand_off(behind, 2, records, totals);
  hand_off(behind, 4, records, totals); // queued; fails on the writer
  EXPECT_THROW(behind.finish(), std::runtime_error);
  EXPECT_THROW(hand_off(behind, 6, records, totals), std::runtime_error);
  EXPECT_EQ(inner.first_runs, (std::vector<std::uint64_t>{0, 2}));
}

TEST(WriteBehindSink, LeavingTheScopeWritesWhatIsQueued) {
  RecordingSink inner;
  std::vector<MissionRecord> records(6);
  std::vector<CellTotals> totals(3);
  {
    WriteBehindSink behind(inner);
    hand_off(behind, 0, records, totals);
    hand_off(behind, 2, records, totals);
  } // as when the sweep throws: the destructor drains the queue
  EXPECT_EQ(inner.first_runs, (std::vector<std::uint64_t>{0, 2}));
}

} // namespace
} // namespace hazsim
