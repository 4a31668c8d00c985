// Table III kept up to date (fusion_table_build.hpp): measured once, then reused while the key of
// its inputs — both caches' keys and every setting — is unchanged, and measured again otherwise.

#include "hazsim/tables/fusion_table_build.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/vision/vision_perception.hpp"

#include "sim_fixtures.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

namespace hazsim {
namespace {

namespace fs = std::filesystem;

struct FusionReuse : ::testing::Test {
  testing::TempDir dir;
  Dataset dataset = testing::small_dataset();
  VisionCache vision = testing::small_vision_cache();
  LanguageCache language = testing::small_language_cache(dataset);
  FusionTableSettings settings = [] {
    FusionTableSettings s;
    s.repeats = 5;
    s.max_words = 3;
    return s;
  }();

  FusionTableFiles files = fusion_table_files(dir.path());

  Derived<StoredFusionTable> build(bool force = false) const {
    CacheSources sources;
    describe_vision_cache(sources, vision, "v.h5");
    describe_language_cache(sources, language, "l.h5");
    return reuse_or_build_fusion_table(dataset, vision, language, settings, sources, dir.path(), force);
  }
};

TEST_F(FusionReuse, MeasuredOnceThenReusedWithTheSameFiles) {
  const Derived<StoredFusionTable> first = build();
  EXPECT_TRUE(first.rebuilt);
  EXPECT_EQ(files.file, dir / "fusion_table.h5");
  EXPECT_EQ(first.content.provenance.inputs_key, fusion_table_provenance(dataset, vision, language, settings).inputs_key);
  const std::string csv = read_file(files.csv);
  const std::string markdown = read_file(files.markdown);
  const std::string h5 = read_file(files.file);
  fs::remove(files.csv);
  fs::remove(files.markdown);
  const Derived<StoredFusionTable> again = build();
  EXPECT_FALSE(again.rebuilt);
  EXPECT_EQ(fusion_table_text(again.content.table, again.content.sources),
            fusion_table_text(first.content.table, first.content.sources));
  EXPECT_EQ(read_file(files.csv), csv); // written again from the stored table
  EXPECT_EQ(read_file(files.markdown), markdown);
  EXPECT_EQ(read_file(files.file), h5); // not rewritten
  EXPECT_TRUE(build(true).rebuilt);     // --force
}

TEST_F(FusionReuse, AnyChangedInputMeasuresAgain) {
  ASSERT_TRUE(build().rebuilt);
  ASSERT_FALSE(build().rebuilt);
  settings.seed = 2;
  EXPECT_TRUE(build().rebuilt);
  settings.repeats = 6;
  EXPECT_TRUE(build().rebuilt);
  settings.max_words = 2;
  EXPECT_TRUE(build().rebuilt);
  settings.fusion.likelihood_floor = 1e-2;
  EXPECT_TRUE(build().rebuilt);
  settings.fusion.prior = {0.1, 0.2, 0.3, 0.2, 0.2};
  EXPECT_TRUE(build().rebuilt);
  vision.provenance.inputs_key = "another vision cache";
  EXPECT_TRUE(build().rebuilt);
  language.provenance.inputs_key = "another language cache";
  EXPECT_TRUE(build().rebuilt);
  EXPECT_FALSE(build().rebuilt);
  testing::write_text(dir / "fusion_table.h5", "damaged");
  EXPECT_TRUE(build().rebuilt);
  EXPECT_FALSE(build().rebuilt);
}

} // namespace
} // namespace hazsim
