#include "hazsim/tables/fusion_table_build.hpp"

#include "hazsim/io/text_file.hpp"

namespace hazsim {

FusionTableFiles fusion_table_files(const std::filesystem::path& directory) {
  return {directory / "fusion_table.h5", directory / "fusion_table.csv", directory / "fusion_table.md"};
}

Derived<StoredFusionTable> reuse_or_build_fusion_table(const Dataset& dataset, const VisionCache& vision,
                                                       const LanguageCache& language,
                                                       const FusionTableSettings& settings,
                                                       const CacheSources& sources,
                                                       const std::filesystem::path& directory, bool force) {
  const Provenance provenance = fusion_table_provenance(dataset, vision, language, settings);
  const FusionTableFiles files = fusion_table_files(directory);
  Derived<StoredFusionTable> built = reuse_or_build(
      files.file, {kFusionTableFiletype, kFusionTableVersion}, provenance.inputs_key, force, load_fusion_table,
      [&] {
        return StoredFusionTable{compute_fusion_table(fusion_table_inputs(dataset, vision, language), settings), sources,
                                 provenance};
      },
      [](const StoredFusionTable& stored, const std::filesystem::path& file) {
        save_fusion_table(file, stored.table, stored.sources, stored.provenance);
      });
  write_file_atomically(files.csv, fusion_table_csv(built.content.table, built.content.sources));
  write_file_atomically(files.markdown, fusion_table_markdown(built.content.table, built.content.sources));
  return built;
}

} // namespace hazsim
