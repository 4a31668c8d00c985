// The Table III file (fusion_table_file.hpp): what is written is read back bit for bit, and a file
// of another layout or with inconsistent contents is refused naming the object.

#include "hazsim/core/error.hpp"
#include "hazsim/tables/fusion_table_file.hpp"
#include "hazsim/io/h5.hpp"

#include "sim_fixtures.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

FusionTable small_table(int repeats = 6, int max_words = 3) {
  const Dataset dataset = testing::small_dataset();
  FusionTableSettings settings;
  settings.repeats = repeats;
  settings.max_words = max_words;
  settings.seed = 11;
  settings.fusion.prior = {0.1, 0.2, 0.3, 0.25, 0.15};
  settings.fusion.likelihood_floor = 2e-3;
  return compute_fusion_table(
      fusion_table_inputs(dataset, testing::small_vision_cache(), testing::small_language_cache(dataset)), settings);
}

const CacheSources kSources = testing::table_sources("surrogate", "surrogate CNN like VGG-13", "detail", "synthetic", "train");

void expect_same_metrics(const DangerMetrics& a, const DangerMetrics& b) {
  EXPECT_EQ(a.count, b.count);
  EXPECT_EQ(a.top1, b.top1); // exact
  EXPECT_EQ(a.rmse, b.rmse);
  EXPECT_EQ(a.off_by_one, b.off_by_one);
}

TEST(FusionTableFile, SavedTablesReadBackBitForBit) {
  TempDir dir;
  const FusionTable table = small_table();
  save_fusion_table(dir / "t.h5", table, kSources, Provenance{"a", "b", "c", "key"});
  const StoredFusionTable stored = load_fusion_table(dir / "t.h5");
  const FusionTable& loaded = stored.table;
  EXPECT_EQ(stored.provenance.inputs_key, "key");
  EXPECT_EQ(stored.sources.vision_label, kSources.vision_label);
  EXPECT_EQ(stored.sources.language_trained_on, "train");
  EXPECT_EQ(loaded.settings.repeats, 6);
  EXPECT_EQ(loaded.settings.seed, 11u);
  EXPECT_EQ(loaded.settings.max_words, 3);
  EXPECT_EQ(loaded.settings.fusion.prior, table.settings.fusion.prior);
  EXPECT_EQ(loaded.settings.fusion.likelihood_floor, 2e-3);
  EXPECT_EQ(loaded.images, table.images);
  EXPECT_EQ(loaded.vision_map_differs, table.vision_map_differs);
  EXPECT_EQ(loaded.language_map_differs, table.language_map_differs);
  ASSERT_EQ(loaded.rows.size(), table.rows.size());
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    EXPECT_EQ(loaded.rows[r].modality, table.rows[r].modality);
    EXPECT_EQ(loaded.rows[r].words, table.rows[r].words);
    EXPECT_EQ(loaded.rows[r].images_short_of_words, table.rows[r].images_short_of_words);
    expect_same_metrics(loaded.rows[r].mean, table.rows[r].mean);
    expect_same_metrics(loaded.rows[r].sd, table.rows[r].sd);
    ASSERT_EQ(loaded.rows[r].per_repeat.size(), 6u);
    for (std::size_t k = 0; k < 6; ++k) {
      expect_same_metrics(loaded.rows[r].per_repeat[k], table.rows[r].per_repeat[k]);
    }
  }
  // Every form printed from the file is the one printed from the measurement.
  EXPECT_EQ(fusion_table_text(loaded, stored.sources), fusion_table_text(table, kSources));
  EXPECT_EQ(fusion_table_csv(loaded, stored.sources), fusion_table_csv(table, kSources));
  EXPECT_EQ(fusion_table_markdown(loaded, stored.sources), fusion_table_markdown(table, kSources));
}

TEST(FusionTableFile, BadFilesAreRefusedNamingTheObject) {
  TempDir dir;
  const auto refused = [&](const FusionTable& table, const CacheSources& sources, const std::string& expected) {
    save_fusion_table(dir / "bad.h5", table, sources, Provenance{"a", "b", "c", "key"});
    try {
      load_fusion_table(dir / "bad.h5");
      ADD_FAILURE() << "accepted a table that should be refused: " << expected;
    } catch (const InputError& error) {
      EXPECT_THAT(error.what(), HasSubstr(expected));
    }
  };
  FusionTable renamed = small_table();
  renamed.rows[2].modality = "VL-7";
  refused(renamed, kSources, "row 2 is 'VL-7' with 1 words, expected 'VL-1' with 1");
  FusionTable too_few = small_table();
  too_few.rows.resize(2);
  refused(too_few, kSources, "expected vision, language and at least VL-1");
  FusionTable out_of_range = small_table();
  out_of_range.rows[0].mean.top1 = 2;
  refused(out_of_range, kSources, "/mean");
  FusionTable bad_prior = small_table();
  bad_prior.settings.fusion.prior = {0.5, 0.5, 0.5, 0.5, 0.5};
  refused(bad_prior, kSources, "does not sum to 1");
  CacheSources unknown = kSources;
  unknown.vision_source = "dream";
  refused(small_table(), unknown, "expected 'surrogate', 'import' or 'none'");

  testing::write_text(dir / "text.h5", "not HDF5");
  EXPECT_THROW(load_fusion_table(dir / "text.h5"), InputError);
  {
    const h5::Node file = h5::Node::create_file(dir / "other.h5");
    h5::stamp_layout(file, "hazsim-language-table", 1);
  }
  EXPECT_THROW(load_fusion_table(dir / "other.h5"), InputError);
}

} // namespace
} // namespace hazsim
