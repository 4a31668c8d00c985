#include "hazsim/data/dataset_import.hpp"
#include "hazsim/core/error.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

using ::testing::HasSubstr;

constexpr const char* kOneImage =
    R"({"format":"hazsim-dataset-json","version":1,"source_sha256":"ab","images":[{"movie":"M","scene":"S",)"
    R"("key":"1","img_path":"test/M/S/img1.png","split":"test","votes":[0,1,2,12,0],"mode":4,"entropy":0.5,)"
    R"("median":4.0,"language":[["fire",5],["smoke",3]]}]})";

TEST(DatasetImportJson, ReadsTheImportersFormat) {
  const Dataset dataset = dataset_from_import_json(kOneImage, "x.json");
  ASSERT_EQ(dataset.images().size(), 1u);
  EXPECT_EQ(dataset.images()[0].mode, 4);
  EXPECT_EQ(dataset.keywords().size(), 2u);
  EXPECT_EQ(dataset.source_sha256(), "ab");
}

TEST(DatasetImportJson, WrongTypesAndShapesAreInputErrors) {
  std::string text = kOneImage;
  EXPECT_THROW(dataset_from_import_json(text.substr(0, 40), "x.json"), InputError);
  text.replace(text.find("\"mode\":4"), 8, "\"mode\":\"4\"");
  try {
    dataset_from_import_json(text, "x.json");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("x.json: images[0]: field 'mode' must be an integer"));
  }
  EXPECT_THROW(dataset_from_import_json(R"({"format":"other","version":1})", "x.json"), InputError);
  EXPECT_THROW(dataset_from_import_json("[]", "x.json"), InputError);
}

// Found by the dataset_json fuzz target: a number beyond double range made nlohmann-json throw
// out_of_range, which escaped as a crash instead of an input error.
TEST(DatasetImportJson, NumberOverflowIsAnInputError) {
  EXPECT_THROW(dataset_from_import_json("11122e312", "x.json"), InputError);
  EXPECT_THROW(dataset_from_import_json(R"({"format":"hazsim-dataset-json","version":1e999})", "x.json"), InputError);
}

// Found by the dataset_json fuzz target: a "format" member that is not a string made
// json::value() throw type_error, which escaped as a crash.
TEST(DatasetImportJson, FormatOfTheWrongTypeIsAnInputError) {
  EXPECT_THROW(dataset_from_import_json(R"({"format":[1],"version":1})", "x.json"), InputError);
  EXPECT_THROW(dataset_from_import_json(R"({"format":"hazsim-dataset-json","version":"1"})", "x.json"), InputError);
}

// Found by the dataset_json fuzz target under UBSan: a vote count of 8.9e22 was converted to int
// by nlohmann-json (undefined behaviour); a rating of 2^32 + 5 would have wrapped to 5.
TEST(DatasetImportJson, CountsAndRatingsMustBeIntegersInRange) {
  std::string text = kOneImage;
  text.replace(text.find("[0,1,2,12,0]"), 12, "[0,1,2,12,8.9e22]");
  EXPECT_THROW(dataset_from_import_json(text, "x.json"), InputError);
  text = kOneImage;
  text.replace(text.find("[0,1,2,12,0]"), 12, "[0,1,2,12.5,0]");
  EXPECT_THROW(dataset_from_import_json(text, "x.json"), InputError);
  text = kOneImage;
  text.replace(text.find("[\"fire\",5]"), 10, "[\"fire\",4294967301]");
  try {
    dataset_from_import_json(text, "x.json");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("images[0].language: a rating must be an integer"));
  }
}

} // namespace
} // namespace hazsim
