// The write-behind sink: every block reaches the wrapped sink whole, in order and from one thread
// at a time, even when the wrapped sink is slow; its failure reaches the sweep.

#include "hazsim/results/write_behind_sink.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

namespace hazsim {
namespace {

// Records what it is given; optionally slow, optionally failing at a block.
class RecordingSink final : public SweepSink {
public:
  std::vector<std::uint64_t> first_runs;
  std::vector<std::uint64_t> successes; // totals[0].successes of each block
  std::atomic<int> inside{0};
  int most_inside = 0;
  std::uint64_t fail_at = ~std::uint64_t{0};
  std::chrono::milliseconds delay{0};

  void write_block(const RunBlock& block) override {
    most_inside = std::max(most_inside, ++inside);
    std::this_thread::sleep_for(delay);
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
  inner.delay = std::chrono::milliseconds(5);
  std::vector<MissionRecord> records(6);
  std::vector<CellTotals> totals(3);
  {
    WriteBehindSink behind(inner);
    for (std::uint64_t first = 0; first < 20; first += 2) {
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
  inner.delay = std::chrono::milliseconds(20);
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
