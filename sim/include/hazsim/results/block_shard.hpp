#pragma once
//! \file block_shard.hpp
//! One block of a sweep with records "all", as the journal keeps it: `block-<first run>.h5`
//! (layout `hazsim-sweep-block` v3 in docs/data-formats.md) holds the block's records, its runs'
//! starts, the planners' per-run metrics and the block's own per-cell totals, with their exact
//! sums. Whoever simulated the block writes it: the journal's writer on one process, or, in an MPI
//! job, the rank that simulated it, which then sends rank 0 only the block's totals — so no record
//! passes through rank 0 (docs/mpi.md). The file is written under a temporary name, fsynced and
//! renamed (AtomicFile), so the journal only ever holds whole blocks. As the totals are exact, a
//! resumed sweep adds the kept blocks' totals up to the same bits in any order.

#include "hazsim/engine/owned_run_block.hpp"
#include "hazsim/engine/sweep.hpp"
#include "hazsim/io/h5.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace hazsim {

class Experiment;

inline constexpr std::string_view kBlockFiletype = "hazsim-sweep-block";
//! 2: paired counts named only_cell/only_baseline; 3: the block's own totals, with exact sums
inline constexpr std::int64_t kBlockVersion = 3;

//! What a block file must say to belong to a journal.
struct BlockShardIdentity {
  std::uint64_t first_run = 0;
  std::uint64_t runs = 0;
  std::uint64_t cells = 0;
  std::string inputs_key; //!< the sweep's sweep_inputs_key
};

//! `<journal directory>/<prefix><first run, 13 digits>.h5`: the journal's files of one block.
std::filesystem::path numbered_file_path(const std::filesystem::path& journal_directory, std::string_view prefix,
                                         std::uint64_t first_run);
//! The first run such a file's name says, or nullopt for a name of another form.
std::optional<std::uint64_t> numbered_file_first_run(const std::string& file_name, std::string_view prefix);
//! `<journal directory>/block-<first run, 13 digits>.h5`.
std::filesystem::path block_shard_path(const std::filesystem::path& journal_directory, std::uint64_t first_run);
//! The first run a block file's name says ("block-0000000001234.h5" → 1234), or nullopt.
std::optional<std::uint64_t> block_shard_first_run(const std::string& file_name);

//! Writes the block (records, starts, metrics and block_totals) into the journal directory,
//! atomically; refuses a non-finite value (NonFiniteResult) before writing anything. The fault
//! point "block-temporary:<index>" is reached once the temporary file is whole.
void write_block_shard(const std::filesystem::path& journal_directory, const std::string& inputs_key,
                       const Experiment& experiment, const RunBlock& block, std::uint64_t block_index);

//! Stamps a journal file of one block (a shard, or a checkpoint of the totals) with its layout and
//! the block it belongs to, as open_block_file checks them.
void stamp_block_identity(const h5::Node& root, std::string_view filetype, std::int64_t version,
                          const BlockShardIdentity& identity);
//! Opens a journal file of one block and checks its layout and that it is the block `identity`
//! describes; InputError naming the file if not.
h5::Node open_block_file(const std::filesystem::path& file, std::string_view filetype, std::int64_t version,
                         const BlockShardIdentity& identity);
//! Opens a block file and checks that it is the block `identity` describes; InputError if not.
h5::Node open_block_shard(const std::filesystem::path& file, const BlockShardIdentity& identity);
//! The block's own totals (per cell), from a file open_block_shard opened.
std::vector<CellTotals> read_shard_totals(const h5::Node& root, std::uint64_t cells);
//! The whole block (OwnedRunBlock::totals empty), from a file open_block_shard opened.
OwnedRunBlock read_block_shard(const h5::Node& root, const Experiment& experiment, const BlockShardIdentity& identity);

} // namespace hazsim
