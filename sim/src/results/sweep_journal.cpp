#include "hazsim/results/sweep_journal.hpp"

#include "hazsim/io/atomic_file.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/core/hash.hpp"
#include "hazsim/results/metric_columns_io.hpp"
#include "hazsim/results/result_guard.hpp"
#include "hazsim/core/fault_injection.hpp"
#include "hazsim/results/cell_totals_io.hpp"
#include "hazsim/results/block_shard.hpp"
#include "hazsim/engine/block_totals.hpp"
#include "hazsim/core/resource_usage.hpp"
#include "hazsim/core/version.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace hazsim {
namespace fs = std::filesystem;

namespace {

constexpr const char* kHeaderName = "journal.json";

std::string header_json(const JournalHeader& header) {
  nlohmann::ordered_json document;
  document["format"] = header.format;
  document["version"] = header.version;
  document["hazsim_version"] = header.hazsim_version;
  document["git_revision"] = header.git_revision;
  document["inputs_key"] = header.inputs_key;
  document["scenario_name"] = header.scenario_name;
  document["scenario_file"] = header.scenario_file;
  document["scenario_sha256"] = header.scenario_sha256;
  document["runs"] = header.runs;
  document["block_runs"] = header.block_runs;
  document["cells"] = header.cells;
  document["records"] = records_mode_name(header.records);
  return document.dump(2) + "\n";
}

JournalHeader parse_header(const fs::path& file) {
  const std::string text = read_file(file);
  try {
    const nlohmann::json document = nlohmann::json::parse(text);
    JournalHeader header;
    header.format = document.at("format").get<std::string>();
    header.version = document.at("version").get<std::int64_t>();
    if (header.format != kJournalFormat) {
      throw InputError(file.string(), "format", "not a hazsim sweep journal ('" + header.format + "')");
    }
    header.hazsim_version = document.at("hazsim_version").get<std::string>();
    header.git_revision = document.at("git_revision").get<std::string>();
    header.inputs_key = document.at("inputs_key").get<std::string>();
    header.scenario_name = document.at("scenario_name").get<std::string>();
    header.scenario_file = document.at("scenario_file").get<std::string>();
    header.scenario_sha256 = document.at("scenario_sha256").get<std::string>();
    header.runs = document.at("runs").get<std::uint64_t>();
    header.block_runs = document.at("block_runs").get<std::uint64_t>();
    header.cells = document.at("cells").get<std::uint64_t>();
    const std::optional<RecordsMode> records = parse_records_mode(document.at("records").get<std::string>());
    if (!records || header.runs == 0 || header.block_runs == 0 || header.cells == 0) {
      throw InputError(file.string(), "", "damaged sweep journal (records, runs, block_runs or cells out of range)");
    }
    header.records = *records;
    return header;
  } catch (const nlohmann::json::exception& error) {
    throw InputError(file.string(), "", std::string("damaged sweep journal: ") + error.what());
  }
}

std::uint64_t runs_of_block(const JournalHeader& header, std::uint64_t first_run) {
  return std::min(header.block_runs, header.runs - first_run);
}

// With records "none", the checkpoint after each block: the cumulative totals, in a file of its own.
constexpr std::string_view kTotalsPrefix = "totals-";
constexpr std::string_view kTotalsFiletype = "hazsim-sweep-totals";
constexpr std::int64_t kTotalsVersion = 1;

// What the journal's files of the block at `first_run` must say. A first run off the journal's
// grid of blocks gives runs 0, which no file says.
BlockShardIdentity identity_of(const JournalHeader& header, std::uint64_t first_run) {
  const bool on_grid = first_run % header.block_runs == 0 && first_run < header.runs;
  return {first_run, on_grid ? runs_of_block(header, first_run) : 0, header.cells, header.inputs_key};
}

std::string shorten(const std::string& key) { return key.substr(0, 12); }

} // namespace

JournalHeader journal_header(const Experiment& experiment, std::uint64_t block_runs) {
  const Scenario& scenario = experiment.scenario();
  JournalHeader header;
  header.hazsim_version = std::string(build_info().version);
  header.git_revision = std::string(build_info().git_revision);
  header.inputs_key = sweep_inputs_key(experiment);
  header.scenario_name = scenario.name;
  header.scenario_file = scenario.file.string();
  header.scenario_sha256 = sha256_bytes(scenario.text);
  header.runs = scenario.runs;
  header.block_runs = block_runs;
  header.cells = experiment.cells().size();
  header.records = scenario.records;
  return header;
}

std::optional<std::string> resume_refusal(const JournalHeader& found, const JournalHeader& expected) {
  if (found.format != expected.format || found.version != expected.version) {
    return fmt::format("its journal is {} version {}, this hazsim reads version {}", found.format, found.version,
                       expected.version);
  }
  if (found.hazsim_version != expected.hazsim_version || found.git_revision != expected.git_revision) {
    return fmt::format("it was started by hazsim {} (revision {}), this is hazsim {} (revision {}); only the same "
                       "hazsim can continue a sweep (start afresh with --restart)",
                       found.hazsim_version, found.git_revision, expected.hazsim_version, expected.git_revision);
  }
  if (found.scenario_sha256 != expected.scenario_sha256) {
    return fmt::format("it is a sweep of another scenario ('{}' from {}, sha256 {}…), not of '{}' from {} "
                       "(sha256 {}…)",
                       found.scenario_name, found.scenario_file, shorten(found.scenario_sha256),
                       expected.scenario_name, expected.scenario_file, shorten(expected.scenario_sha256));
  }
  if (found.runs != expected.runs) {
    return fmt::format("it is a sweep of {} runs, not {} (give the same --runs)", found.runs, expected.runs);
  }
  if (found.records != expected.records) {
    return fmt::format("it keeps records \"{}\", not \"{}\" (give the same --records)", records_mode_name(found.records),
                       records_mode_name(expected.records));
  }
  if (found.block_runs != expected.block_runs) {
    return fmt::format("it is written in blocks of {} runs, not {} (leave out --block-runs)", found.block_runs,
                       expected.block_runs);
  }
  if (found.inputs_key != expected.inputs_key || found.cells != expected.cells) {
    return fmt::format("its inputs (resolved scenario, dataset or perception caches) differ from this sweep's "
                       "(inputs key {}… there, {}… here)",
                       shorten(found.inputs_key), shorten(expected.inputs_key));
  }
  return std::nullopt;
}

fs::path SweepJournal::directory_of(const fs::path& out) { return out / "sweep.journal"; }

bool SweepJournal::exists(const fs::path& out) { return fs::exists(directory_of(out) / kHeaderName); }

SweepJournal::SweepJournal(fs::path directory, JournalHeader header, const Experiment& experiment)
    : directory_(std::move(directory)), header_(std::move(header)), experiment_(&experiment),
      totals_(header_.cells) {}

SweepJournal::SweepJournal(SweepJournal&& other) noexcept
    : directory_(std::move(other.directory_)), header_(std::move(other.header_)), experiment_(other.experiment_),
      runs_done_(other.runs_done_), totals_(std::move(other.totals_)), blocks_(std::move(other.blocks_)),
      lock_fd_(std::exchange(other.lock_fd_, -1)) {}

SweepJournal::~SweepJournal() {
  if (lock_fd_ >= 0) {
    ::close(lock_fd_); // releases the lock
  }
}

bool SweepJournal::in_use(const fs::path& out) {
  const int fd = ::open(directory_of(out).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    return false;
  }
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd); // releases the lock if this took it
  return held;
}

// One sweep at a time per journal: a second one would interleave block files.
void SweepJournal::lock() {
  lock_fd_ = ::open(directory_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (lock_fd_ < 0) {
    throw InputError(directory_.string(), "", std::string("cannot open: ") + std::strerror(errno));
  }
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    throw UsageError(directory_.string() + ": another hazsim sweep is writing to this directory");
  }
}

SweepJournal SweepJournal::create(const fs::path& out, const JournalHeader& header, const Experiment& experiment) {
  const fs::path directory = directory_of(out);
  std::error_code error;
  fs::create_directories(directory, error);
  if (error) {
    throw InputError(directory.string(), "", "cannot create directory: " + error.message());
  }
  SweepJournal journal(directory, header, experiment);
  journal.lock();
  if (exists(out)) {
    throw UsageError(out.string() + ": already holds an interrupted sweep"); // checked by the caller; raced
  }
  write_file_atomically(directory / kHeaderName, header_json(header));
  return journal;
}

JournalHeader SweepJournal::read_header(const fs::path& out) { return parse_header(directory_of(out) / kHeaderName); }

SweepJournal SweepJournal::open(const fs::path& out, const Experiment& experiment) {
  SweepJournal journal(directory_of(out), read_header(out), experiment);
  journal.lock();
  const JournalHeader& header = journal.header_;
  const bool records = header.records == RecordsMode::all;
  std::vector<std::uint64_t> found;
  for (const fs::directory_entry& entry : fs::directory_iterator(journal.directory_)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp-") != std::string::npos) {
      fs::remove(entry.path()); // a write the crash interrupted
    } else if (const std::optional<std::uint64_t> first =
                   records ? block_shard_first_run(name) : numbered_file_first_run(name, kTotalsPrefix)) {
      found.push_back(*first);
    }
  }
  std::sort(found.begin(), found.end());
  // With records, the blocks must follow each other from run 0; without, the latest is the checkpoint.
  std::size_t usable = 0;
  if (records) {
    for (std::uint64_t expected = 0; usable < found.size() && found[usable] == expected; ++usable) {
      expected += runs_of_block(header, expected);
    }
  } else if (!found.empty()) {
    for (std::size_t i = 0; i + 1 < found.size(); ++i) {
      fs::remove(journal.block_path(found[i])); // superseded (the crash came before its removal)
    }
    found = {found.back()};
    usable = 1;
  }
  for (std::size_t i = usable; i < found.size(); ++i) {
    fs::remove(journal.block_path(found[i])); // after a gap: unusable without the missing block
  }
  found.resize(usable);
  if (records) {
    // Each is whole, this journal's and has the experiment's metric columns; the totals are the
    // sum of the blocks' own, the same bits in any order (exact sums).
    for (std::uint64_t first : found) {
      const h5::Node root = open_block_shard(journal.block_path(first), identity_of(header, first));
      read_metric_rows(root.group("runs"), experiment, runs_of_block(header, first));
      add_totals(read_shard_totals(root, header.cells), journal.totals_);
    }
  } else if (!found.empty()) {
    const h5::Node root = open_block_file(journal.block_path(found.back()), kTotalsFiletype, kTotalsVersion,
                                          identity_of(header, found.back()));
    journal.totals_ = read_cell_totals(root.group("totals"), header.cells);
  }
  if (!found.empty()) {
    journal.runs_done_ = found.back() + runs_of_block(header, found.back());
  }
  journal.blocks_ = std::move(found);
  return journal;
}

fs::path SweepJournal::block_path(std::uint64_t first_run) const {
  return header_.records == RecordsMode::all ? block_shard_path(directory_, first_run)
                                             : numbered_file_path(directory_, kTotalsPrefix, first_run);
}

void SweepJournal::write_block(const RunBlock& block) {
  const double began = thread_cpu_seconds();
  write_block_timed(block);
  write_cpu_seconds_ += thread_cpu_seconds() - began;
}

void SweepJournal::write_block_timed(const RunBlock& block) {
  if (block.first_run != runs_done_ || block.cells != header_.cells ||
      block.runs != runs_of_block(header_, block.first_run)) {
    throw std::logic_error("SweepJournal: blocks out of order or of the wrong size");
  }
  const fs::path destination = block_path(block.first_run);
  const std::uint64_t index = block.first_run / header_.block_runs;
  if (header_.records == RecordsMode::none) {
    write_checkpoint(block, destination, index);
  } else if (!block.records_elsewhere) {
    write_block_shard(directory_, header_.inputs_key, *experiment_, block, index);
  } else {
    require_finite_block(*experiment_, block, destination.string());
    if (!fs::exists(destination)) { // written by the MPI rank that simulated the block
      throw InputError(destination.string(), "",
                       "the block file written by the rank that simulated it is not here: every rank must write to "
                       "the same output directory, on a file system that all nodes share");
    }
  }
  blocks_.push_back(block.first_run);
  runs_done_ = block.first_run + block.runs;
  totals_.assign(block.totals.begin(), block.totals.end());
  reach_fault_point("block-committed", index);
}

// Records "none": the totals after the block, in place of the previous block's.
void SweepJournal::write_checkpoint(const RunBlock& block, const fs::path& destination, std::uint64_t index) {
  require_finite_block(*experiment_, block, destination.string());
  {
    AtomicFile output(destination);
    {
      const h5::Node root = h5::Node::create_file(output.temporary_path());
      stamp_block_identity(root, kTotalsFiletype, kTotalsVersion,
                           {block.first_run, block.runs, block.cells, header_.inputs_key});
      CellTotalsFields fields = CellTotalsFields::of(*experiment_);
      fields.exact = true;
      write_cell_totals(root.create_group("totals"), block.totals, fields);
    } // closed before the fsync and rename
    reach_fault_point("block-temporary", index);
    output.commit();
  }
  if (!blocks_.empty()) {
    fs::remove(block_path(blocks_.back())); // superseded by the new checkpoint
    blocks_.clear();
  }
}

void SweepJournal::replay_records(const std::function<void(const RunBlock&)>& visit) const {
  if (header_.records != RecordsMode::all) {
    return;
  }
  std::vector<CellTotals> totals(header_.cells);
  for (std::uint64_t first : blocks_) {
    const BlockShardIdentity identity = identity_of(header_, first);
    OwnedRunBlock block = read_block_shard(open_block_shard(block_path(first), identity), *experiment_, identity);
    add_totals(block.block_totals, totals);
    block.totals = totals;
    visit(block.view());
  }
}

void SweepJournal::remove() {
  if (lock_fd_ >= 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
  }
  std::error_code error;
  fs::remove_all(directory_, error);
  if (error) {
    throw InputError(directory_.string(), "", "cannot remove the finished sweep's journal: " + error.message());
  }
}

} // namespace hazsim
