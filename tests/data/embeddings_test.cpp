#include "hazsim/data/embedding_import.hpp"
#include "hazsim/data/embeddings.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/io/h5.hpp"

#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;
using testing::write_text;

TEST(RealEmbeddings, FireHasAHundredFiniteValues) {
  const EmbeddingStore& store = testing::real_embeddings();
  EXPECT_EQ(store.dimensions(), 100);
  EXPECT_EQ(store.size(), 341479u);
  const auto fire = store.find("fire");
  ASSERT_TRUE(fire.has_value());
  ASSERT_EQ(fire->size(), 100u);
  double norm = 0;
  for (float value : *fire) {
    EXPECT_TRUE(std::isfinite(value));
    norm += double(value) * value;
  }
  // The wink package records each vector's L2 norm; for "fire" it is 5.83545764.
  EXPECT_NEAR(std::sqrt(norm), 5.83545764, 1e-5);
  EXPECT_FLOAT_EQ((*fire)[0], -0.26872f);
}

TEST(RealEmbeddings, UnknownWordsAreReportedAsUnknown) {
  const EmbeddingStore& store = testing::real_embeddings();
  EXPECT_FALSE(store.find("zzqqxxnotaword").has_value());
  EXPECT_FALSE(store.find("Fire").has_value()); // the store is lower-case; callers normalise
  EXPECT_FALSE(store.find("").has_value());
}

TEST(Embeddings, GloveTextRoundTripsThroughTheStore) {
  TempDir dir;
  write_text(dir / "g.txt", "fire 1 2 3\nsmoke -0.5 0.25 1e-3\n");
  ASSERT_EQ(convert_embeddings(dir / "g.txt", dir / "s.h5", 3, false), ConversionOutcome::converted);
  EXPECT_EQ(convert_embeddings(dir / "g.txt", dir / "s.h5", 3, false), ConversionOutcome::up_to_date);
  const EmbeddingStore store = EmbeddingStore::load(dir / "s.h5");
  EXPECT_EQ(store.size(), 2u);
  EXPECT_EQ(store.source().format, "glove-text");
  const auto smoke = store.find("smoke");
  ASSERT_TRUE(smoke);
  EXPECT_EQ(std::vector<float>(smoke->begin(), smoke->end()), (std::vector<float>{-0.5f, 0.25f, 1e-3f}));
  EXPECT_EQ(store.word(0), "fire");
  // A changed input is converted again.
  write_text(dir / "g.txt", "fire 1 2 3\n");
  EXPECT_EQ(convert_embeddings(dir / "g.txt", dir / "s.h5", 3, false), ConversionOutcome::converted);
  EXPECT_EQ(EmbeddingStore::load(dir / "s.h5").size(), 1u);
}

TEST(Embeddings, StoreSurvivesAMove) {
  TempDir dir;
  write_text(dir / "g.txt", "a 1\nb 2\n"); // tiny words: views must not point into moved-from memory
  convert_embeddings(dir / "g.txt", dir / "s.h5", 1, false);
  EmbeddingStore first = EmbeddingStore::load(dir / "s.h5");
  EmbeddingStore second = std::move(first);
  ASSERT_TRUE(second.find("b"));
  EXPECT_EQ((*second.find("b"))[0], 2.0f);
}

TEST(Embeddings, GloveTextOfTheWrongDimensionIsRefused) {
  TempDir dir;
  write_text(dir / "glove.6B.50d.txt", "fire 1 2\nsmoke 1 2\n");
  try {
    convert_embeddings(dir / "glove.6B.50d.txt", dir / "s.h5", 3, false);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("glove.6B.50d.txt: line 1: 2 values, expected 3"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "s.h5"));
}

TEST(Embeddings, GloveTextWithBadNumbersIsRefused) {
  TempDir dir;
  write_text(dir / "g.txt", "fire 1 2 3\nsmoke 1 nan 3\n");
  EXPECT_THROW(convert_embeddings(dir / "g.txt", dir / "s.h5", 3, false), InputError);
  write_text(dir / "g.txt", "");
  EXPECT_THROW(convert_embeddings(dir / "g.txt", dir / "s.h5", 3, false), InputError);
}

constexpr const char* kWink =
    R"({"precision":8,"l2NormIndex":3,"wordIndex":4,"size":2,"dimensions":3,"words":["fire","calm"],)"
    R"("vectors":{"fire":[1,0.5,-2,2.29,0],"calm":[0,0,1e-2,0.01,1]},"unkVector":[0,0,0,0,0]})";

TEST(Embeddings, WinkJsonIsStreamed) {
  TempDir dir;
  write_text(dir / "w.json", kWink);
  convert_embeddings(dir / "w.json", dir / "s.h5", 3, false);
  const EmbeddingStore store = EmbeddingStore::load(dir / "s.h5");
  EXPECT_EQ(store.source().format, "wink-json");
  ASSERT_EQ(store.size(), 2u);
  const auto fire = store.find("fire");
  ASSERT_TRUE(fire);
  EXPECT_EQ(std::vector<float>(fire->begin(), fire->end()), (std::vector<float>{1.0f, 0.5f, -2.0f}));
}

TEST(Embeddings, WinkJsonOfAnotherDimensionIsRefused) {
  TempDir dir;
  write_text(dir / "w.json", kWink);
  try {
    convert_embeddings(dir / "w.json", dir / "s.h5", 100, false);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("w.json: dimensions: the file holds 3-d vectors, expected 100"));
  }
}

// Found by fuzzing (wink_json): a dimension beyond any integer was cast to long long for the
// message, which is undefined behaviour.
TEST(Embeddings, WinkJsonWithAHugeDimensionIsRefused) {
  TempDir dir;
  write_text(dir / "w.json", R"({"precision":8,"dimensions":3.06e25,"words":[],"vectors":{}})");
  try {
    convert_embeddings(dir / "w.json", dir / "s.h5", 100, false);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("w.json: dimensions: the file holds 3.06e+25-d vectors, expected 100"));
  }
}

TEST(Embeddings, TruncatedWinkJsonIsRefused) {
  TempDir dir;
  const std::string text = kWink;
  write_text(dir / "w.json", text.substr(0, text.size() / 2));
  try {
    convert_embeddings(dir / "w.json", dir / "s.h5", 3, false);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("invalid or truncated JSON"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "s.h5"));
}

TEST(Embeddings, TruncatedStoreIsRefused) {
  TempDir dir;
  testing::truncate_copy(testing::real_embedding_file(), dir / "cut.h5", 1 << 20);
  EXPECT_THROW(EmbeddingStore::load(dir / "cut.h5"), InputError);
}

// Found by the long fuzz campaign (hdf5_layout): a `words` attribute near 2^63 made the reader
// multiply past the range of a signed integer before it had looked at the vectors' shape.
TEST(Embeddings, AWordCountTheVectorsDoNotHoldIsRefusedBeforeAnyAllocation) {
  TempDir dir;
  EmbeddingStore::save(dir / "store.h5", EmbeddingTable{2, {"fire", "calm"}, {1, 2, 3, 4}},
                       EmbeddingSource{"f", "glove-text", "ab"});
  for (const std::int64_t words : {std::int64_t{3}, std::int64_t{1} << 40, std::numeric_limits<std::int64_t>::max()}) {
    {
      const h5::Node file = h5::Node::open_file_rw(dir / "store.h5");
      file.set_attribute("words", words);
    }
    try {
      EmbeddingStore::load(dir / "store.h5");
      ADD_FAILURE() << "words = " << words << " was accepted";
    } catch (const InputError& error) {
      EXPECT_THAT(error.what(), ::testing::AnyOf(HasSubstr("vectors"), HasSubstr("implausible"))) << words;
    }
  }
}

} // namespace
} // namespace hazsim
