#pragma once
//! \file sweep_journal.hpp
//! The journal that makes a sweep crash-safe and resumable: `<out>/sweep.journal/` holds
//! `journal.json` (what the sweep is: hazsim's version and revision, the inputs key, the
//! scenario's SHA-256, runs, block size, cells, records mode) and one HDF5 file per finished block.
//! With records "all" that is the block's shard (block_shard.hpp: its records, metrics and own
//! totals), written by whoever simulated it — in an MPI job, the rank that did, so that no record
//! passes through rank 0. With records "none" it is a checkpoint of the cumulative totals after the
//! block (`totals-<first run>.h5`), and only the latest is kept (O(1) files). Every file is
//! written under a temporary name, fsynced, renamed and the directory fsynced (AtomicFile), so
//! after a crash the journal holds whole blocks only. Resuming restores the totals exactly — the
//! latest checkpoint, or the sum of the kept blocks' own totals, which are exact sums — so the
//! resumed sweep's results are bit-identical to an unbroken one's.
//!
//! Fault injection for the tests: HAZSIM_TEST_KILL_AT=<point>:<block index> makes the process
//! SIGKILL itself at a named point (core/fault_injection.hpp, docs/data-formats.md).

#include "hazsim/scenario/experiment.hpp"
#include "hazsim/scenario/scenario.hpp"
#include "hazsim/engine/sweep.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace hazsim {

inline constexpr std::string_view kJournalFormat = "hazsim-sweep-journal";
inline constexpr std::int64_t kJournalVersion = 2; // 2: block files hold their own totals, with exact sums

//! What `journal.json` says about the sweep it belongs to.
struct JournalHeader {
  std::string format{kJournalFormat};
  std::int64_t version = kJournalVersion;
  std::string hazsim_version;
  std::string git_revision;
  std::string inputs_key; //!< sweep_inputs_key(experiment)
  std::string scenario_name;
  std::string scenario_file;
  std::string scenario_sha256;
  std::uint64_t runs = 0;
  std::uint64_t block_runs = 0;
  std::uint64_t cells = 0;
  RecordsMode records = RecordsMode::all;
};

//! The header a sweep of `experiment` in blocks of `block_runs` runs writes.
JournalHeader journal_header(const Experiment& experiment, std::uint64_t block_runs);

//! Why a journal cannot be resumed by a sweep that expects `expected` (one sentence), or nullopt.
std::optional<std::string> resume_refusal(const JournalHeader& found, const JournalHeader& expected);

class SweepJournal final : public SweepSink {
public:
  //! `<out>/sweep.journal`.
  static std::filesystem::path directory_of(const std::filesystem::path& out);
  //! Whether `out` holds a journal (an interrupted sweep).
  static bool exists(const std::filesystem::path& out);
  //! Whether a running sweep holds the journal's lock now (then it is not interrupted).
  static bool in_use(const std::filesystem::path& out);
  //! Starts a journal in `out` (which must not hold one).
  static SweepJournal create(const std::filesystem::path& out, const JournalHeader& header,
                             const Experiment& experiment);
  //! Reads only `journal.json` of the journal in `out` (to describe or check it).
  static JournalHeader read_header(const std::filesystem::path& out);
  //! Opens the journal in `out` to continue it: removes temporaries left by a crash, finds the
  //! last whole block (with records: the longest chain of consecutive blocks from run 0) and
  //! removes block files that cannot be used. The caller has checked the header. InputError when
  //! a kept block lacks a metric column that the experiment's planners declare.
  static SweepJournal open(const std::filesystem::path& out, const Experiment& experiment);

  SweepJournal(SweepJournal&&) noexcept;
  SweepJournal& operator=(SweepJournal&&) = delete;
  ~SweepJournal() override;

  const JournalHeader& header() const { return header_; }
  //! Runs 0 .. runs_done() − 1 are in the journal.
  std::uint64_t runs_done() const { return runs_done_; }
  //! The per-cell totals over those runs (all zero when none is done).
  const std::vector<CellTotals>& totals() const { return totals_; }

  //! Records the block as done. With records "all", writes its shard, atomically, or, when the
  //! block's records are elsewhere (an MPI rank wrote the shard), checks that the shard is there;
  //! with "none", writes the checkpoint of `block.totals` and removes the previous one.
  void write_block(const RunBlock& block) override;
  //! The CPU time write_block has taken so far, on whichever thread called it (seconds).
  double write_cpu_seconds() const { return write_cpu_seconds_; }
  //! Hands every block's records to `visit` in run order, one block in memory at a time
  //! (records "all" only; with "none" there is nothing to replay).
  void replay_records(const std::function<void(const RunBlock&)>& visit) const;
  //! Deletes the journal (after the results are in place).
  void remove();

private:
  SweepJournal(std::filesystem::path directory, JournalHeader header, const Experiment& experiment);
  std::filesystem::path block_path(std::uint64_t first_run) const; // the block's file, of either kind
  void write_block_timed(const RunBlock& block);
  void write_checkpoint(const RunBlock& block, const std::filesystem::path& destination, std::uint64_t index);
  void lock();

  std::filesystem::path directory_;
  JournalHeader header_;
  const Experiment* experiment_;
  std::uint64_t runs_done_ = 0;
  std::vector<CellTotals> totals_;
  std::vector<std::uint64_t> blocks_; //!< first runs of the block files kept, ascending
  int lock_fd_ = -1;
  double write_cpu_seconds_ = 0;
};

} // namespace hazsim
