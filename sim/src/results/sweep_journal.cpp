#include "hazsim/results/sweep_journal.hpp"

#include "hazsim/io/atomic_file.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/core/hash.hpp"
#include "hazsim/results/metric_columns_io.hpp"
#include "hazsim/results/record_columns.hpp"
#include "hazsim/results/result_guard.hpp"
#include "hazsim/core/fault_injection.hpp"
#include "hazsim/results/cell_totals_io.hpp"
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
constexpr std::string_view kBlockPrefix = "block-";
constexpr std::string_view kBlockSuffix = ".h5";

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

// "block-0000000001234.h5" → 1234; anything else → nullopt.
std::optional<std::uint64_t> block_first_run(const std::string& name) {
  if (name.size() <= kBlockPrefix.size() + kBlockSuffix.size() || !name.starts_with(kBlockPrefix) ||
      !name.ends_with(kBlockSuffix)) {
    return std::nullopt;
  }
  const char* begin = name.data() + kBlockPrefix.size();
  const char* end = name.data() + name.size() - kBlockSuffix.size();
  std::uint64_t value = 0;
  const auto [stop, error] = std::from_chars(begin, end, value);
  if (error != std::errc{} || stop != end) {
    return std::nullopt;
  }
  return value;
}

void write_records(const h5::Node& group, const Experiment& experiment, const RunBlock& block) {
  const std::vector<hsize_t> shape{block.runs, block.cells};
  const RecordColumns columns = RecordColumns::of(block.records);
  group.write<std::uint32_t>("start", block.starts);
  group.write("end", columns.end, shape);
  group.write("steps", columns.steps, shape);
  group.write("replans", columns.replans, shape);
  group.write("final_vertex", columns.final_vertex, shape);
  group.write("time", columns.time, shape);
  group.write("path_length", columns.path_length, shape);
  write_metric_columns(group, experiment, block);
}

std::vector<MissionRecord> read_records(const h5::Node& group, std::uint64_t runs, std::size_t cells) {
  const std::vector<hsize_t> shape{runs, cells};
  const auto end = group.read_shaped<std::uint8_t>("end", shape);
  const auto steps = group.read_shaped<std::uint32_t>("steps", shape);
  const auto replans = group.read_shaped<std::uint32_t>("replans", shape);
  const auto final_vertex = group.read_shaped<std::uint32_t>("final_vertex", shape);
  const auto time = group.read_shaped<double>("time", shape);
  const auto path_length = group.read_shaped<double>("path_length", shape);
  std::vector<MissionRecord> records(end.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (!is_end_code(end[i])) {
      group.fail("end", fmt::format("element {}: {} is not a mission end", i, end[i]));
    }
    records[i] = MissionRecord{static_cast<MissionEnd>(end[i]), steps[i], replans[i], time[i], path_length[i],
                               final_vertex[i]};
  }
  return records;
}

std::uint64_t runs_of_block(const JournalHeader& header, std::uint64_t first_run) {
  return std::min(header.block_runs, header.runs - first_run);
}

// Opens a block file and checks that it is the block its name says, of this journal.
h5::Node open_block(const fs::path& file, const JournalHeader& header, std::uint64_t first_run) {
  h5::Node root = h5::Node::open_file(file);
  h5::require_layout(root, kBlockFiletype, kBlockVersion);
  const bool on_grid = first_run % header.block_runs == 0 && first_run < header.runs;
  if (!on_grid || root.int_attribute("first_run") != static_cast<std::int64_t>(first_run) ||
      root.int_attribute("runs") != static_cast<std::int64_t>(on_grid ? runs_of_block(header, first_run) : 0) ||
      root.int_attribute("cells") != static_cast<std::int64_t>(header.cells) ||
      root.string_attribute("inputs_key") != header.inputs_key) {
    throw InputError(file.string(), "", "block file does not belong to this journal (remove it to redo its runs)");
  }
  return root;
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
  std::vector<std::uint64_t> found;
  for (const fs::directory_entry& entry : fs::directory_iterator(journal.directory_)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp-") != std::string::npos) {
      fs::remove(entry.path()); // a write the crash interrupted
    } else if (const std::optional<std::uint64_t> first = block_first_run(name)) {
      found.push_back(*first);
    }
  }
  std::sort(found.begin(), found.end());
  // With records, the blocks must follow each other from run 0; without, the latest is the checkpoint.
  std::size_t usable = 0;
  if (header.records == RecordsMode::all) {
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
  for (std::uint64_t first : found) {
    const h5::Node root = open_block(journal.block_path(first), header, first); // each is whole and this journal's
    if (header.records == RecordsMode::all) {
      read_metric_rows(root.group("runs"), experiment, runs_of_block(header, first)); // with its metric columns
    }
  }
  if (!found.empty()) {
    const std::uint64_t last = found.back();
    const h5::Node root = open_block(journal.block_path(last), header, last);
    journal.totals_ = read_cell_totals(root.group("totals"), header.cells);
    journal.runs_done_ = last + runs_of_block(header, last);
  }
  journal.blocks_ = std::move(found);
  return journal;
}

fs::path SweepJournal::block_path(std::uint64_t first_run) const {
  return directory_ / fmt::format("{}{:013}{}", kBlockPrefix, first_run, kBlockSuffix);
}

void SweepJournal::write_block(const RunBlock& block) {
  if (block.first_run != runs_done_ || block.cells != header_.cells ||
      block.runs != runs_of_block(header_, block.first_run)) {
    throw std::logic_error("SweepJournal: blocks out of order or of the wrong size");
  }
  const fs::path destination = block_path(block.first_run);
  require_finite_block(*experiment_, block, destination.string());
  const std::uint64_t index = block.first_run / header_.block_runs;
  {
    AtomicFile output(destination);
    {
      const h5::Node root = h5::Node::create_file(output.temporary_path());
      h5::stamp_layout(root, kBlockFiletype, kBlockVersion);
      root.set_attribute("first_run", static_cast<std::int64_t>(block.first_run));
      root.set_attribute("runs", static_cast<std::int64_t>(block.runs));
      root.set_attribute("cells", static_cast<std::int64_t>(block.cells));
      root.set_attribute("inputs_key", header_.inputs_key);
      write_cell_totals(root.create_group("totals"), block.totals, CellTotalsFields::of(*experiment_));
      if (header_.records == RecordsMode::all) {
        write_records(root.create_group("runs"), *experiment_, block);
      }
    } // closed before the fsync and rename
    reach_fault_point("block-temporary", index);
    output.commit();
  }
  if (header_.records == RecordsMode::none && !blocks_.empty()) {
    fs::remove(block_path(blocks_.back())); // superseded by the new checkpoint
    blocks_.clear();
  }
  blocks_.push_back(block.first_run);
  runs_done_ = block.first_run + block.runs;
  totals_.assign(block.totals.begin(), block.totals.end());
  reach_fault_point("block-committed", index);
}

void SweepJournal::replay_records(const std::function<void(const RunBlock&)>& visit) const {
  if (header_.records != RecordsMode::all) {
    return;
  }
  for (std::uint64_t first : blocks_) {
    const h5::Node root = open_block(block_path(first), header_, first);
    const std::uint64_t runs = runs_of_block(header_, first);
    const std::vector<MissionRecord> records = read_records(root.group("runs"), runs, header_.cells);
    const std::vector<VertexIndex> starts = root.group("runs").read_shaped<VertexIndex>("start", {runs});
    const std::vector<CellTotals> totals = read_cell_totals(root.group("totals"), header_.cells);
    const std::vector<double> metrics = read_metric_rows(root.group("runs"), *experiment_, runs);
    visit(RunBlock{first, runs, header_.cells, records, starts, totals, metrics});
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
