#include "hazsim/tables/fusion_table_file.hpp"

#include "hazsim/fusion/fusion_settings_io.hpp"
#include "hazsim/io/atomic_file.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/tables/paper_tables.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace hazsim {
namespace {

constexpr hsize_t kMetricCount = 3; // top1, rmse, off_by_1

// A fraction of images (top-1, off-by-1) or an RMSE in levels, as a metric or its sd can be.
bool plausible(double value, double largest) { return std::isfinite(value) && value >= 0 && value <= largest; }

// Metric triples [rows × per_row × 3] as DangerMetrics over `images` images, each checked.
std::vector<DangerMetrics> metrics_of(const h5::Node& file, std::string_view name, const std::vector<double>& values,
                                      std::size_t images) {
  std::vector<DangerMetrics> metrics;
  for (std::size_t i = 0; i + 2 < values.size(); i += kMetricCount) {
    const DangerMetrics m{images, values[i], values[i + 1], values[i + 2]};
    if (!plausible(m.top1, 1) || !plausible(m.rmse, kDangerLevels - 1) || !plausible(m.off_by_one, 1)) {
      file.fail(name, fmt::format("entry {}: a metric is not finite or out of range", i / kMetricCount));
    }
    metrics.push_back(m);
  }
  return metrics;
}

// A non-negative integer attribute that fits the field it goes to.
std::int64_t count_attribute(const h5::Node& file, std::string_view name, std::int64_t smallest) {
  const std::int64_t value = file.int_attribute(name);
  if (value < smallest) {
    file.fail(name, fmt::format("is {}, expected at least {}", value, smallest));
  }
  return value;
}

} // namespace

void save_fusion_table(const std::filesystem::path& path, const FusionTable& table, const CacheSources& sources,
                       const Provenance& provenance) {
  const auto rows = static_cast<hsize_t>(table.rows.size());
  const auto repeats = static_cast<hsize_t>(table.settings.repeats);
  std::vector<std::string> modality;
  std::vector<std::int32_t> words;
  std::vector<std::int64_t> short_of_words;
  std::vector<double> per_repeat, mean, sd, paper, alpha;
  auto append = [](std::vector<double>& to, const DangerMetrics& m) {
    to.insert(to.end(), {m.top1, m.rmse, m.off_by_one});
  };
  for (const FusionTableRow& row : table.rows) {
    modality.push_back(row.modality);
    words.push_back(row.words);
    alpha.push_back(row.alpha);
    short_of_words.push_back(static_cast<std::int64_t>(row.images_short_of_words));
    for (const DangerMetrics& m : row.per_repeat) {
      append(per_repeat, m);
    }
    append(mean, row.mean);
    append(sd, row.sd);
    const auto published = find_paper_table_three_row(row.modality);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    paper.insert(paper.end(), {published ? published->top1_percent / 100 : nan, published ? published->rmse : nan,
                               published ? published->off_by_one_percent / 100 : nan});
  }
  AtomicFile output(path);
  {
    const h5::Node file = h5::Node::create_file(output.temporary_path());
    h5::stamp_layout(file, kFusionTableFiletype, kFusionTableVersion);
    write_provenance(file, provenance);
    file.set_attribute("metrics", "top1,rmse,off_by_1");
    file.set_attribute("repeats", static_cast<std::int64_t>(table.settings.repeats));
    file.set_attribute("seed", static_cast<std::int64_t>(table.settings.seed));
    file.set_attribute("images", static_cast<std::int64_t>(table.images));
    write_cache_sources(file, sources);
    file.set_attribute("vision_map_differs", static_cast<std::int64_t>(table.vision_map_differs));
    file.set_attribute("language_map_differs", table.language_map_differs);
    write_fusion_settings(file, table.settings.fusion);
    file.write_strings("modality", modality);
    file.write("words", words);
    file.write("alpha", alpha);
    file.write("images_short_of_words", short_of_words);
    file.write("per_repeat", per_repeat, {rows, repeats, 3});
    file.write("mean", mean, {rows, 3});
    file.write("sd", sd, {rows, 3});
    file.write("paper", paper, {rows, 3});
  }
  output.commit();
}


namespace {

// The caches of a table: both were read, so there is a vision source.
CacheSources read_sources(const h5::Node& file) {
  CacheSources sources = read_cache_sources(file);
  if (!sources.has_vision()) {
    file.fail("vision_source", "is 'none': a fusion table is measured from a vision cache");
  }
  return sources;
}

// The settings and the table-wide counts; returns the number of repeats the rows must hold.
std::int64_t read_settings(const h5::Node& file, FusionTable& table) {
  const std::int64_t repeats = count_attribute(file, "repeats", 1);
  if (repeats > std::numeric_limits<int>::max()) {
    file.fail("repeats", "is too large");
  }
  table.settings.repeats = static_cast<int>(repeats);
  table.settings.seed = static_cast<std::uint64_t>(file.int_attribute("seed")); // written as its int64 bits
  table.images = static_cast<std::size_t>(count_attribute(file, "images", 1));
  table.settings.fusion = read_fusion_settings(file);
  table.vision_map_differs = static_cast<std::size_t>(count_attribute(file, "vision_map_differs", 0));
  if (table.vision_map_differs > table.images) {
    file.fail("vision_map_differs", "exceeds the number of images");
  }
  table.language_map_differs = file.double_attribute("language_map_differs");
  if (!plausible(table.language_map_differs, 1)) {
    file.fail("language_map_differs", "is not a fraction");
  }

  return repeats;
}

// Rows: vision, language, VL-1 … VL-M, then VLt-1 … VLt-T, each checked against its name.
void read_rows(const h5::Node& file, std::int64_t repeats, FusionTable& table) {
  const std::vector<std::string> modality = file.read_strings("modality");
  if (modality.size() < 3) {
    file.fail("modality", fmt::format("holds {} rows, expected vision, language and at least VL-1", modality.size()));
  }
  const auto rows = static_cast<hsize_t>(modality.size());
  const auto words = file.read_shaped<std::int32_t>("words", {rows});
  const auto alpha = file.read_shaped<double>("alpha", {rows});
  const auto short_of_words = file.read_shaped<std::int64_t>("images_short_of_words", {rows});
  const auto per_repeat = metrics_of(
      file, "per_repeat", file.read_shaped<double>("per_repeat", {rows, static_cast<hsize_t>(repeats), kMetricCount}),
      table.images);
  const auto mean = metrics_of(file, "mean", file.read_shaped<double>("mean", {rows, kMetricCount}), table.images);
  const auto sd = metrics_of(file, "sd", file.read_shaped<double>("sd", {rows, kMetricCount}), table.images);
  file.read_shaped<double>("paper", {rows, kMetricCount}); // the published numbers are looked up, not read
  // Rows: vision, language, VL-1 … VL-M, then VLt-1 … VLt-T (T ≤ M, none without tempering).
  std::size_t fused_rows = 0;
  while (2 + fused_rows < rows && modality[2 + fused_rows].starts_with("VL-")) {
    ++fused_rows;
  }
  for (std::size_t r = 0; r < rows; ++r) {
    FusionTableRow row;
    row.modality = modality[r];
    row.words = words[r];
    row.alpha = alpha[r];
    const bool tempered = r >= 2 + fused_rows;
    const std::size_t m = tempered ? r - 1 - fused_rows : r - 1;
    const int expected_words = r == 0 ? 0 : r == 1 ? 1 : static_cast<int>(m);
    const std::string expected_name = r == 0   ? "vision"
                                      : r == 1 ? "language"
                                               : fmt::format("{}-{}", tempered ? "VLt" : "VL", m);
    if (row.modality != expected_name || row.words != expected_words || (tempered && m > fused_rows)) {
      file.fail("modality", fmt::format("row {} is '{}' with {} words, expected '{}' with {}", r, row.modality,
                                        row.words, expected_name, expected_words));
    }
    if (!std::isfinite(row.alpha) || row.alpha <= 0 || (!tempered && row.alpha != 1)) {
      file.fail("alpha", fmt::format("row {}: {} is not the exponent of a {} row", r, row.alpha,
                                     tempered ? "tempered" : "plain"));
    }
    if (tempered) {
      table.settings.tempered_alpha.push_back(row.alpha);
    }
    if (short_of_words[r] < 0 || static_cast<std::uint64_t>(short_of_words[r]) > table.images) {
      file.fail("images_short_of_words", fmt::format("row {}: not a number of images", r));
    }
    row.images_short_of_words = static_cast<std::size_t>(short_of_words[r]);
    const auto first = per_repeat.begin() + static_cast<std::ptrdiff_t>(r * static_cast<std::size_t>(repeats));
    row.per_repeat.assign(first, first + static_cast<std::ptrdiff_t>(repeats));
    row.mean = mean[r];
    row.sd = sd[r];
    table.rows.push_back(std::move(row));
  }
  table.settings.max_words = static_cast<int>(fused_rows);
}

} // namespace

StoredFusionTable load_fusion_table(const std::filesystem::path& path) {
  const h5::Node file = h5::open_layout(path, kFusionTableFiletype, kFusionTableVersion);
  StoredFusionTable stored;
  stored.provenance = read_provenance(file);
  stored.sources = read_sources(file);
  read_rows(file, read_settings(file, stored.table), stored.table);
  return stored;
}

} // namespace hazsim
