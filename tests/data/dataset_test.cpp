#include "hazsim/data/dataset.hpp"
#include "hazsim/data/dataset_stats.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/io/h5.hpp"

#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::real_dataset;
using testing::TempDir;

// The figures the paper and the dataset's README give, recomputed from the imported data.
TEST(RealDataset, HasThePublishedCounts) {
  const DatasetStats stats = compute_stats(real_dataset());
  EXPECT_EQ(stats.images, 1002u);
  EXPECT_EQ(stats.movies, 17u);
  EXPECT_EQ(stats.scenes, 74u);
  EXPECT_EQ(stats.split_images, (std::array<std::size_t, 3>{795, 106, 101}));
  EXPECT_EQ(stats.split_scenes, (std::array<std::size_t, 3>{56, 10, 8}));
  EXPECT_EQ(stats.keyword_tuples, 44992u);
  EXPECT_EQ(stats.unique_keywords, 4720u);
  EXPECT_EQ(stats.mode_counts, (std::array<std::size_t, 5>{158, 172, 172, 201, 299}));
  EXPECT_EQ(stats.images_by_vote_total, (std::map<int, std::size_t>{{14, 11}, {15, 991}}));
  EXPECT_EQ(stats.tied_images, 138u);
}

TEST(RealDataset, StoredModeFollowsTheTieRule) {
  int tied = 0;
  for (const Image& image : real_dataset().images()) {
    const auto top = *std::max_element(image.votes.begin(), image.votes.end());
    if (has_tied_mode(image.votes)) {
      ++tied;
      int sum = 0, count = 0;
      for (int level = 1; level <= 5; ++level) {
        if (image.votes[level - 1] == top) {
          sum += level;
          ++count;
        }
      }
      EXPECT_EQ(image.mode, sum / count) << image.img_path;
    } else {
      const auto argmax = std::max_element(image.votes.begin(), image.votes.end()) - image.votes.begin() + 1;
      EXPECT_EQ(image.mode, argmax) << image.img_path;
    }
    EXPECT_EQ(image.mode, ground_truth_level(image.votes)) << image.img_path;
  }
  EXPECT_EQ(tied, 138);
}

TEST(RealDataset, KeywordsAreGroupedByImage) {
  const Dataset& dataset = real_dataset();
  std::size_t total = 0;
  for (std::size_t i = 0; i < dataset.images().size(); ++i) {
    for (const KeywordTuple& tuple : dataset.keywords_of(i)) {
      EXPECT_EQ(tuple.image, i);
    }
    total += dataset.keywords_of(i).size();
  }
  EXPECT_EQ(total, dataset.keywords().size());
  const auto first = dataset.find_image("train/EscapeFromNewYork/Bridge_129/img15.png");
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(dataset.images()[*first].votes, (DangerVotes{1, 5, 4, 5, 0}));
  EXPECT_EQ(dataset.keywords_of(*first).front().text, "man looking at man");
}

TEST(RealDataset, TestScenesAreThePapersEight) {
  std::vector<std::string> test_scenes;
  for (const Scene& scene : real_dataset().scenes()) {
    if (scene.split == Split::test) {
      test_scenes.push_back(scene.id());
    }
  }
  EXPECT_THAT(test_scenes, ::testing::UnorderedElementsAre(
                               "EscapeFromLA/Sewer_104", "Earthquake/Bar_58", "Earthquake/Office_58",
                               "TheFinalDestination/BurningRoom_111", "Titanic/InitialHit_142",
                               "Titanic/BoatOutside_233", "Titanic/FancyInterior_59",
                               "ThePoseidonAdventure/FireWaterStairs_146"));
}

Image make_image(std::string movie, std::string scene, std::string path, Split split, DangerVotes votes) {
  Image image;
  image.movie = std::move(movie);
  image.scene = std::move(scene);
  image.key = "1";
  image.img_path = std::move(path);
  image.split = split;
  image.votes = votes;
  image.mode = ground_truth_level(votes);
  return image;
}

TEST(Dataset, RoundTripsThroughHdf5) {
  TempDir dir;
  std::vector<Image> images{make_image("M", "S1", "a.png", Split::train, {15, 0, 0, 0, 0}),
                            make_image("M", "S2", "b.png", Split::test, {0, 0, 7, 8, 0})};
  std::vector<KeywordTuple> keywords{{1, "Fire ", 5}, {0, "calm", 1}, {1, "smoke", 4}};
  const Dataset original = Dataset::from_records(images, keywords, "abc", "test");
  original.save(dir / "d.h5");
  const Dataset loaded = Dataset::load(dir / "d.h5");
  ASSERT_EQ(loaded.images().size(), 2u);
  EXPECT_EQ(loaded.images()[1].votes, (DangerVotes{0, 0, 7, 8, 0}));
  EXPECT_EQ(loaded.images()[1].split, Split::test);
  EXPECT_EQ(loaded.scenes().size(), 2u);
  EXPECT_EQ(loaded.source_sha256(), "abc");
  ASSERT_EQ(loaded.keywords_of(1).size(), 2u);
  EXPECT_EQ(loaded.keywords_of(1)[0].text, "Fire ");
  EXPECT_EQ(loaded.keywords_of(0)[0].rating, 1);
  EXPECT_FALSE(std::filesystem::exists(dir / "d.h5.tmp"));
}

TEST(Dataset, RefusesASceneInTwoSplits) {
  std::vector<Image> images{make_image("M", "S", "a.png", Split::train, {15, 0, 0, 0, 0}),
                            make_image("M", "S", "b.png", Split::val, {15, 0, 0, 0, 0})};
  try {
    Dataset::from_records(images, {}, "", "x.json");
    FAIL() << "accepted a scene in two splits";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("x.json: image 1 (M/S/1): scene M/S is in both train and val"));
  }
}

// The long fuzz campaign's finding (hdf5_layout): two counts of 2³¹ − 1 overflowed an image's total.
TEST(Dataset, RefusesAVoteCountNoAnnotatorsCouldGive) {
  const auto image = make_image("M", "S", "a.png", Split::train, {2147483647, 2147483647, 0, 0, 0});
  try {
    Dataset::from_records({image}, {}, "", "x.h5");
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("x.h5: image 0 ("));
    EXPECT_THAT(error.what(), HasSubstr("): a vote count above 1000000 (votes count annotators)"));
  }
  EXPECT_NO_THROW(Dataset::from_records({make_image("M", "S", "a.png", Split::train, {1000000, 0, 0, 0, 0})}, {}, "", "x.h5"));
}

TEST(Dataset, RefusesBadValues) {
  auto image = make_image("M", "S", "a.png", Split::train, {15, 0, 0, 0, 0});
  image.mode = 6;
  EXPECT_THROW(Dataset::from_records({image}, {}, "", "x"), InputError);
  image.mode = 1;
  image.votes[2] = -1;
  EXPECT_THROW(Dataset::from_records({image}, {}, "", "x"), InputError);
  image.votes[2] = 0;
  EXPECT_THROW(Dataset::from_records({image}, {{0, "w", 0}}, "", "x"), InputError);
  EXPECT_THROW(Dataset::from_records({image}, {{3, "w", 2}}, "", "x"), InputError);
  EXPECT_THROW(Dataset::from_records({image, image}, {}, "", "x"), InputError); // duplicate img_path
  EXPECT_NO_THROW(Dataset::from_records({image}, {{0, "w", 2}}, "", "x"));
}

TEST(Dataset, RefusesAnotherLayoutVersion) {
  TempDir dir;
  {
    const h5::Node file = h5::Node::create_file(dir / "old.h5");
    h5::stamp_layout(file, Dataset::kFiletype, Dataset::kVersion + 1);
  }
  try {
    Dataset::load(dir / "old.h5");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("old.h5: layout version 2, this hazsim reads version 1"));
  }
}

TEST(Dataset, RefusesATruncatedFile) {
  TempDir dir;
  testing::truncate_copy(testing::real_dataset_file(), dir / "cut.h5", 40000);
  try {
    Dataset::load(dir / "cut.h5");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("cut.h5"));
  }
}

} // namespace
} // namespace hazsim
