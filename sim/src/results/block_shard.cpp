#include "hazsim/results/block_shard.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/fault_injection.hpp"
#include "hazsim/io/atomic_file.hpp"
#include "hazsim/results/cell_totals_io.hpp"
#include "hazsim/results/metric_columns_io.hpp"
#include "hazsim/results/record_columns.hpp"
#include "hazsim/results/result_guard.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <fmt/format.h>

#include <charconv>

namespace hazsim {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kBlockPrefix = "block-";
constexpr std::string_view kBlockSuffix = ".h5";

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

} // namespace

fs::path numbered_file_path(const fs::path& journal_directory, std::string_view prefix, std::uint64_t first_run) {
  return journal_directory / fmt::format("{}{:013}{}", prefix, first_run, kBlockSuffix);
}

fs::path block_shard_path(const fs::path& journal_directory, std::uint64_t first_run) {
  return numbered_file_path(journal_directory, kBlockPrefix, first_run);
}

std::optional<std::uint64_t> block_shard_first_run(const std::string& name) {
  return numbered_file_first_run(name, kBlockPrefix);
}

std::optional<std::uint64_t> numbered_file_first_run(const std::string& name, std::string_view prefix) {
  if (name.size() <= prefix.size() + kBlockSuffix.size() || !name.starts_with(prefix) || !name.ends_with(kBlockSuffix)) {
    return std::nullopt;
  }
  const char* begin = name.data() + prefix.size();
  const char* end = name.data() + name.size() - kBlockSuffix.size();
  std::uint64_t value = 0;
  const auto [stop, error] = std::from_chars(begin, end, value);
  if (error != std::errc{} || stop != end) {
    return std::nullopt;
  }
  return value;
}

void write_block_shard(const fs::path& journal_directory, const std::string& inputs_key, const Experiment& experiment,
                       const RunBlock& block, std::uint64_t block_index) {
  if (block.records_elsewhere || block.block_totals.size() != block.cells) {
    throw std::logic_error("write_block_shard: the block needs its records and its own totals");
  }
  const fs::path destination = block_shard_path(journal_directory, block.first_run);
  require_finite_block(experiment, block, destination.string());
  AtomicFile output(destination);
  {
    const h5::Node root = h5::Node::create_file(output.temporary_path());
    stamp_block_identity(root, kBlockFiletype, kBlockVersion, {block.first_run, block.runs, block.cells, inputs_key});
    CellTotalsFields fields = CellTotalsFields::of(experiment);
    fields.exact = true;
    write_cell_totals(root.create_group("block_totals"), block.block_totals, fields);
    write_records(root.create_group("runs"), experiment, block);
  } // closed before the fsync and rename
  reach_fault_point("block-temporary", block_index);
  output.commit();
}

void stamp_block_identity(const h5::Node& root, std::string_view filetype, std::int64_t version,
                          const BlockShardIdentity& identity) {
  h5::stamp_layout(root, filetype, version);
  root.set_attribute("first_run", static_cast<std::int64_t>(identity.first_run));
  root.set_attribute("runs", static_cast<std::int64_t>(identity.runs));
  root.set_attribute("cells", static_cast<std::int64_t>(identity.cells));
  root.set_attribute("inputs_key", identity.inputs_key);
}

h5::Node open_block_file(const fs::path& file, std::string_view filetype, std::int64_t version,
                         const BlockShardIdentity& identity) {
  h5::Node root = h5::Node::open_file(file);
  h5::require_layout(root, filetype, version);
  if (root.int_attribute("first_run") != static_cast<std::int64_t>(identity.first_run) ||
      root.int_attribute("runs") != static_cast<std::int64_t>(identity.runs) ||
      root.int_attribute("cells") != static_cast<std::int64_t>(identity.cells) ||
      root.string_attribute("inputs_key") != identity.inputs_key) {
    throw InputError(file.string(), "", "file does not belong to this journal (remove it to redo its runs)");
  }
  return root;
}

h5::Node open_block_shard(const fs::path& file, const BlockShardIdentity& identity) {
  return open_block_file(file, kBlockFiletype, kBlockVersion, identity);
}

std::vector<CellTotals> read_shard_totals(const h5::Node& root, std::uint64_t cells) {
  return read_cell_totals(root.group("block_totals"), cells);
}

OwnedRunBlock read_block_shard(const h5::Node& root, const Experiment& experiment, const BlockShardIdentity& identity) {
  const h5::Node runs = root.group("runs");
  OwnedRunBlock block;
  block.first_run = identity.first_run;
  block.runs = identity.runs;
  block.cells = identity.cells;
  block.records = read_records(runs, identity.runs, identity.cells);
  block.starts = runs.read_shaped<VertexIndex>("start", {identity.runs});
  block.metrics = read_metric_rows(runs, experiment, identity.runs);
  block.block_totals = read_shard_totals(root, identity.cells);
  return block;
}

} // namespace hazsim
