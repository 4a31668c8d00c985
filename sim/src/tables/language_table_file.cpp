#include "hazsim/tables/language_table_file.hpp"

#include "hazsim/core/version.hpp"
#include "hazsim/io/atomic_file.hpp"
#include "hazsim/io/h5.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace hazsim {
namespace {

constexpr hsize_t kMetricCount = 3;     // top1, rmse, off_by_1
constexpr hsize_t kSplitCountFields = 4; // tuples, single_word, out_of_vocabulary, used
constexpr const char* kSplitNames = "train,val,test";
constexpr const char* kCountNames = "tuples,single_word,out_of_vocabulary,used";

// A fraction of tuples (top-1, off-by-1) or an RMSE in levels, as a metric can be.
bool plausible(double value, double largest) { return std::isfinite(value) && value >= 0 && value <= largest; }

} // namespace

void save_language_table(const std::filesystem::path& path, const LanguageTable& table) {
  std::vector<std::string> models, solvers;
  std::vector<double> metrics, seconds;
  std::vector<std::uint64_t> tuples;
  for (const LanguageTableRow& row : table.rows) {
    models.push_back(row.model);
    solvers.push_back(row.solver);
    metrics.insert(metrics.end(), {row.metrics.top1, row.metrics.rmse, row.metrics.off_by_one});
    tuples.push_back(row.metrics.count);
    seconds.push_back(row.seconds);
  }
  std::vector<std::uint64_t> counts;
  for (const LanguageSplitCounts& split : table.counts) {
    counts.insert(counts.end(), {split.tuples, split.single_word, split.out_of_vocabulary, split.used});
  }
  AtomicFile output(path);
  {
    const h5::Node file = h5::Node::create_file(output.temporary_path());
    h5::stamp_layout(file, kLanguageTableFiletype, kLanguageTableVersion);
    write_provenance(file, table.provenance);
    file.set_attribute("hazsim_version", std::string(build_info().version));
    file.set_attribute("inputs", table.inputs);
    file.set_attribute("metrics", "top1,rmse,off_by_1");
    file.write_strings("model", models);
    file.write_strings("solver", solvers);
    file.write("metrics", metrics, {models.size(), kMetricCount});
    file.write("test_tuples", tuples);
    file.write("seconds", seconds);
    file.write("split_counts", counts, {static_cast<hsize_t>(kSplitCount), kSplitCountFields});
    file.set_attribute("split_names", kSplitNames);
    file.set_attribute("count_names", kCountNames);
  }
  output.commit();
}

LanguageTable load_language_table(const std::filesystem::path& path) {
  const h5::Node file = h5::open_layout(path, kLanguageTableFiletype, kLanguageTableVersion);
  LanguageTable table;
  table.provenance = read_provenance(file);
  table.inputs = file.string_attribute("inputs");

  const std::vector<std::string> models = file.read_strings("model");
  if (models.empty()) {
    file.fail("model", "holds no rows");
  }
  const std::vector<std::string>& known = table_model_names();
  std::set<std::string> seen;
  for (const std::string& model : models) {
    if (std::find(known.begin(), known.end(), model) == known.end()) {
      file.fail("model", fmt::format("unknown model '{}'", model));
    }
    if (!seen.insert(model).second) {
      file.fail("model", fmt::format("model '{}' appears twice", model));
    }
  }
  const hsize_t rows = models.size();
  const auto metrics = file.read_shaped<double>("metrics", {rows, kMetricCount});
  const auto tuples = file.read_shaped<std::uint64_t>("test_tuples", {rows});
  const auto seconds = file.read_shaped<double>("seconds", {rows});
  const std::vector<std::string> solvers = file.read_strings("solver");
  if (solvers.size() != rows) {
    file.fail("solver", fmt::format("holds {} entries for {} models", solvers.size(), rows));
  }
  for (std::size_t r = 0; r < rows; ++r) {
    LanguageTableRow row;
    row.model = models[r];
    row.metrics = DangerMetrics{tuples[r], metrics[3 * r], metrics[3 * r + 1], metrics[3 * r + 2]};
    row.seconds = seconds[r];
    row.solver = solvers[r];
    if (!plausible(row.metrics.top1, 1) || !plausible(row.metrics.rmse, kDangerLevels - 1) ||
        !plausible(row.metrics.off_by_one, 1)) {
      file.fail("metrics", fmt::format("row {} ({}): a metric is not finite or out of range", r, row.model));
    }
    if (!std::isfinite(row.seconds) || row.seconds < 0) {
      file.fail("seconds", fmt::format("row {} ({}): not a wall time", r, row.model));
    }
    table.rows.push_back(std::move(row));
  }

  const auto counts = file.read_shaped<std::uint64_t>("split_counts", {static_cast<hsize_t>(kSplitCount), kSplitCountFields});
  for (std::size_t split = 0; split < static_cast<std::size_t>(kSplitCount); ++split) {
    const std::uint64_t* c = &counts[kSplitCountFields * split];
    if (c[1] > c[0] || c[2] > c[1] || c[3] != c[1] - c[2]) {
      file.fail("split_counts", fmt::format("split {}: counts {} {} {} {} are inconsistent (expected "
                                            "out_of_vocabulary ≤ single_word ≤ tuples, used = single_word − "
                                            "out_of_vocabulary)",
                                            split, c[0], c[1], c[2], c[3]));
    }
    table.counts[split] = LanguageSplitCounts{c[0], c[1], c[2], c[3]};
  }
  for (const LanguageTableRow& row : table.rows) {
    if (row.metrics.count != table.counts[static_cast<std::size_t>(Split::test)].used) {
      file.fail("test_tuples", fmt::format("{}: evaluated on {} tuples, but the test split has {} usable ones",
                                           row.model, row.metrics.count,
                                           table.counts[static_cast<std::size_t>(Split::test)].used));
    }
  }
  return table;
}

} // namespace hazsim
