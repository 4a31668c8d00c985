#include "hazsim/tables/paper_tables.hpp"

#include <gtest/gtest.h>

namespace hazsim {
namespace {

TEST(PaperTables, TableOneHasEveryRowByNameInEitherSpelling) {
  EXPECT_EQ(paper_table_one().size(), 16u);
  const auto vgg13 = find_paper_table_one_row("VGG-13");
  ASSERT_TRUE(vgg13);
  EXPECT_EQ(vgg13->top1_percent, 47.5);
  EXPECT_EQ(vgg13->rmse, 1.24);
  EXPECT_EQ(vgg13->off_by_one_percent, 79.2);
  EXPECT_EQ(find_paper_table_one_row("VGGNet-13")->name, "VGG-13");
  EXPECT_EQ(find_paper_table_one_row("efficientnet-B4")->top1_percent, 47.5);
  EXPECT_EQ(find_paper_table_one_row("Randomized")->rmse, 2.0);
  EXPECT_FALSE(find_paper_table_one_row("VGG-19"));
  EXPECT_EQ(paper_table_one_names().substr(0, 23), "VGG-11, VGG-13, VGG-16,");
}

TEST(PaperTables, TableThreeStopsAtFiveWords) {
  EXPECT_EQ(find_paper_table_three_row("VL-5")->rmse, 1.03);
  EXPECT_EQ(find_paper_table_three_row("language")->top1_percent, 37.6);
  EXPECT_FALSE(find_paper_table_three_row("VL-6"));
}

} // namespace
} // namespace hazsim
