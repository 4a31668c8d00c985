// The scenes of a split with their size and danger (`hazsim data scenes`).

#include "hazsim/data/scene_summary.hpp"

#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

using ::testing::HasSubstr;

TEST(SceneSummaries, CountImagesAndLevelsAndAverageTheVotesMeanLevel) {
  const std::vector<SceneSummary> scenes = scene_summaries(testing::small_dataset(), Split::test);
  ASSERT_EQ(scenes.size(), 2u); // the training scene is not a test scene
  EXPECT_EQ(scenes[0].id, "Calm/Room_1");
  EXPECT_EQ(scenes[0].images, 2u);
  EXPECT_DOUBLE_EQ(scenes[0].mean_level, (1.0 + (10.0 + 2 * 5.0) / 15.0) / 2); // votes {15,0,…} and {10,5,0,…}
  EXPECT_EQ(scenes[0].levels, (std::array<std::size_t, 5>{2, 0, 0, 0, 0}));
  EXPECT_EQ(scenes[0].mode, 1);
  EXPECT_EQ(scenes[1].id, "Fire/Hall_2");
  EXPECT_DOUBLE_EQ(scenes[1].mean_level, ((3 * 3 + 4 * 4 + 5 * 8) / 15.0 + (2 * 3 + 3 * 3 + 4 * 3 + 5 * 6) / 15.0) / 2);
  EXPECT_EQ(scenes[1].levels, (std::array<std::size_t, 5>{0, 0, 0, 0, 2}));
  EXPECT_EQ(scenes[1].mode, 5);
  const std::vector<SceneSummary> train = scene_summaries(testing::small_dataset(), Split::train);
  ASSERT_EQ(train.size(), 1u);
  EXPECT_EQ(train[0].id, "Train/Other_3");
  EXPECT_EQ(train[0].mode, 3);
  EXPECT_TRUE(scene_summaries(testing::small_dataset(), Split::val).empty());
}

TEST(SceneSummaries, ModeTiesGoToTheLowerLevel) {
  // One image of level 2 and one of level 4 in one scene.
  std::vector<Image> images;
  for (const DangerVotes& votes : {DangerVotes{0, 15, 0, 0, 0}, DangerVotes{0, 0, 0, 15, 0}}) {
    Image image;
    image.movie = "Tie";
    image.scene = "Hall";
    image.img_path = "test/tie/" + std::to_string(images.size()) + ".png";
    image.key = image.img_path;
    image.split = Split::test;
    image.votes = votes;
    image.mode = ground_truth_level(votes);
    images.push_back(image);
  }
  const auto tie = scene_summaries(Dataset::from_records(images, {}, "tie", "tie"), Split::test);
  ASSERT_EQ(tie.size(), 1u);
  EXPECT_EQ(tie[0].levels, (std::array<std::size_t, 5>{0, 1, 0, 1, 0}));
  EXPECT_EQ(tie[0].mode, 2);
}

TEST(SceneSummaries, PrintAsATableAndAsCsv) {
  const auto scenes = scene_summaries(testing::small_dataset(), Split::test);
  const std::string text = scene_summaries_text(scenes);
  EXPECT_THAT(text, HasSubstr("scene        images  mean level  mode  D=1  D=2  D=3  D=4  D=5\n"));
  EXPECT_THAT(text, HasSubstr("Fire/Hall_2       2        4.07     5    0    0    0    0    2\n"));
  const std::string csv = scene_summaries_csv(scenes);
  EXPECT_THAT(csv, HasSubstr(fmt::format("scene,images,mean_level,mode,level_1,level_2,level_3,level_4,level_5\n"
                                         "Calm/Room_1,2,{},1,2,0,0,0,0\n",
                                         scenes[0].mean_level))); // the mean in full precision
}

} // namespace
} // namespace hazsim
