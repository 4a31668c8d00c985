#pragma once
//! \file metric_columns_io.hpp
//! The planners' per-run metrics (planners/planner_metrics.hpp) as HDF5 columns: the one writer
//! and reader of their layout, in results.h5 and in the journal's block files alike. Under the
//! `runs` group, `metrics/<c>/` for every cell c whose planner declares metrics (c as the cell's
//! row in `cells/*`, in decimal), with `@planner` (the cell's planner label) and `@names` (its
//! metrics in declaration order, comma-separated); in it one float64 dataset per metric, named
//! after it, one value per run in run order. No `metrics` group when no planner declares any, so
//! such a sweep's files are what they were before metrics existed.

#include "hazsim/engine/sweep.hpp"
#include "hazsim/io/h5.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

class Experiment;

//! results.h5: the groups and their empty datasets, growing along the run axis in chunks of
//! `chunk_rows` values.
void create_metric_columns(const h5::Node& runs, const Experiment& experiment, hsize_t chunk_rows);
//! results.h5: appends the block's values to every column.
void append_metric_columns(const h5::Node& runs, const Experiment& experiment, const RunBlock& block);

//! A block file: the groups with the block's values.
void write_metric_columns(const h5::Node& runs, const Experiment& experiment, const RunBlock& block);
//! A block file's values back as RunBlock::metrics rows ([run][MetricRow offset]); InputError
//! when a column is missing or does not hold `run_count` values.
std::vector<double> read_metric_rows(const h5::Node& runs, const Experiment& experiment, std::uint64_t run_count);

//! The column of metric `metric` of cell `cell` (its row in `cells/*`) of a finished results.h5
//! with records "all": one value per run, in run order. InputError naming the file and the object
//! when the file is not such a results.h5, the cell has no such metric (the message lists the
//! ones it has), or the column is malformed (not [runs] numbers, or a value that is not finite).
std::vector<double> read_metric_column(const std::filesystem::path& results, std::size_t cell,
                                       std::string_view metric);

//! The same from the open group `runs/metrics/<cell>` of a file already checked (its planner
//! label `planner` and `runs` for the messages and the shape): a reader of every column opens the
//! file once.
std::vector<double> read_metric_values(const h5::Node& cell_metrics, std::size_t cell, const std::string& planner,
                                       std::string_view metric, std::uint64_t runs);

} // namespace hazsim
