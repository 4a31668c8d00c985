#include "hazsim/tables/fusion_table_build.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/file_io.hpp"
#include "hazsim/vision/vision_perception.hpp"

#include <optional>

namespace hazsim {
namespace {

// The table in `file` when it holds one with this inputs key; an unreadable file counts as stale.
std::optional<StoredFusionTable> current_table(const std::filesystem::path& file, const std::string& key) {
  std::error_code error;
  if (!std::filesystem::exists(file, error)) {
    return std::nullopt;
  }
  try {
    StoredFusionTable stored = load_fusion_table(file);
    return stored.provenance.inputs_key == key ? std::optional<StoredFusionTable>(std::move(stored)) : std::nullopt;
  } catch (const InputError&) {
    return std::nullopt;
  }
}

} // namespace

FusionTableBuild measure_or_reuse_fusion_table(const Dataset& dataset, const VisionCache& vision,
                                               const LanguageCache& language, const FusionTableSettings& settings,
                                               const FusionTableSources& sources,
                                               const std::filesystem::path& directory, bool force) {
  const Provenance provenance = fusion_table_provenance(dataset, vision, language, settings);
  FusionTableBuild build;
  build.file = directory / "fusion_table.h5";
  build.csv = directory / "fusion_table.csv";
  build.markdown = directory / "fusion_table.md";
  std::optional<StoredFusionTable> found = force ? std::nullopt : current_table(build.file, provenance.inputs_key);
  if (found) {
    build.stored = std::move(*found);
  } else {
    build.stored.table = compute_fusion_table(fusion_table_inputs(dataset, vision, language), settings);
    build.stored.sources = sources;
    build.stored.provenance = provenance;
    build.rebuilt = true;
  }
  const FusionTable& table = build.stored.table;
  const FusionTableSources& stored = build.stored.sources;
  write_file_atomically(build.csv, fusion_table_csv(table, stored));
  write_file_atomically(build.markdown, fusion_table_markdown(table, stored));
  if (build.rebuilt) {
    save_fusion_table(build.file, table, stored, provenance);
  }
  return build;
}

} // namespace hazsim
