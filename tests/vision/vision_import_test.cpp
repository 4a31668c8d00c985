#include "hazsim/core/error.hpp"
#include "hazsim/vision/vision_import.hpp"

#include "synthetic_data.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

using ::testing::HasSubstr;

const Dataset& dataset() {
  static const Dataset synthetic = testing::synthetic_dataset();
  return synthetic;
}

std::string path(std::size_t image) { return dataset().images()[image].img_path; }

std::string import_error(const std::string& text) {
  try {
    parse_vision_outputs(text, "preds.csv", dataset());
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(VisionImport, ReadsConfidencesNormalisedWithAHeader) {
  const std::string text = "img_path,c1,c2,c3,c4,c5\n" + path(0) + ",1,1,4,2,2\n" + path(3) + ", 0 ,0,0,0.5, 0.1\n";
  const ImportedVisionOutputs imported = parse_vision_outputs(text, "preds.csv", dataset());
  EXPECT_EQ(imported.format, VisionImportFormat::confidences);
  EXPECT_EQ(imported.rows, 2u);
  EXPECT_EQ(imported.prediction[0], 3);
  EXPECT_NEAR(imported.confidence[0][2], 0.4, 1e-15);
  EXPECT_EQ(imported.prediction[3], 4);
  EXPECT_NEAR(imported.confidence[3][4], 0.1 / 0.6, 1e-15);
  EXPECT_EQ(imported.prediction[1], 0); // no row: no prediction
  EXPECT_EQ(imported.confidence[1], DangerPmf{});
  EXPECT_EQ(imported.prediction.size(), dataset().images().size());
}

TEST(VisionImport, ReadsClassesAsOneHotWithoutAHeaderAndToleratesCrLfBomAndBlankLines) {
  const std::string text = "\xEF\xBB\xBF" + path(2) + ",5\r\n\r\n  \n" + path(4) + ",1\r\n";
  const ImportedVisionOutputs imported = parse_vision_outputs(text, "preds.csv", dataset());
  EXPECT_EQ(imported.format, VisionImportFormat::classes);
  EXPECT_EQ(imported.rows, 2u);
  EXPECT_EQ(imported.prediction[2], 5);
  EXPECT_EQ(imported.confidence[2], (DangerPmf{0, 0, 0, 0, 1}));
  EXPECT_EQ(imported.prediction[4], 1);
}

TEST(VisionImport, TiesGoToTheLowerLevel) {
  const ImportedVisionOutputs imported = parse_vision_outputs(path(0) + ",0,3,1,3,0\n", "preds.csv", dataset());
  EXPECT_EQ(imported.prediction[0], 2);
}

TEST(VisionImport, EveryErrorNamesTheFileAndLine) {
  const std::string ok = path(0) + ",0.1,0.2,0.3,0.2,0.2\n";
  const std::string ok_class = path(0) + ",3\n";
  EXPECT_EQ(import_error("img_path,c1,c2,c3,c4,c5\n" + ok + "test/nowhere/img1.png,1,0,0,0,0\n"),
            "preds.csv: line 3: unknown img_path 'test/nowhere/img1.png' (not an image of the dataset)");
  EXPECT_EQ(import_error(ok + path(1) + ",1,0,0,0,0\n" + path(0) + ",0,0,1,0,0\n"),
            "preds.csv: line 3: duplicate img_path '" + path(0) + "' (first on line 1)");
  EXPECT_EQ(import_error(ok + path(1) + ",1,0,nan,0,0\n"), "preds.csv: line 2: c3 = 'nan' is not finite");
  EXPECT_EQ(import_error(ok + path(1) + ",1,0,0,inf,0\n"), "preds.csv: line 2: c4 = 'inf' is not finite");
  EXPECT_EQ(import_error(ok + path(1) + ",1,-0.5,0,0,0\n"), "preds.csv: line 2: c2 = -0.5 is negative");
  EXPECT_EQ(import_error(ok + path(1) + ",1,x,0,0,0\n"), "preds.csv: line 2: c2 = 'x' is not a number");
  EXPECT_EQ(import_error(ok + path(1) + ",1,,0,0,0\n"), "preds.csv: line 2: c2 = '' is not a number");
  EXPECT_EQ(import_error(ok + path(1) + ",0,0,0,0,0\n"),
            "preds.csv: line 2: the confidences sum to 0 (or overflow): they cannot be normalised");
  EXPECT_EQ(import_error(ok + path(1) + ",1,0,0,0\n"),
            "preds.csv: line 2: 5 columns, expected 6 as on line 1 (img_path,c1,c2,c3,c4,c5)");
  EXPECT_EQ(import_error(ok_class + path(1) + ",0.2,0.2,0.2,0.2,0.2\n"),
            "preds.csv: line 2: 6 columns, expected 2 as on line 1 (img_path,class)");
  EXPECT_EQ(import_error(path(0) + ",1,2,3\n"),
            "preds.csv: line 1: 4 columns, expected 6 (img_path,c1,c2,c3,c4,c5) or 2 (img_path,class)");
  EXPECT_EQ(import_error("img_path,class,extra\n"),
            "preds.csv: line 1: 3 columns, expected 6 (img_path,c1,c2,c3,c4,c5) or 2 (img_path,class)");
  for (const std::string bad : {"0", "6", "2.5", "three", "-1", ""}) {
    EXPECT_EQ(import_error(ok_class + path(1) + "," + bad + "\n"),
              "preds.csv: line 2: class '" + bad + "' is not a danger level 1..5");
  }
  EXPECT_EQ(import_error(ok_class + ",3\n"), "preds.csv: line 2: empty img_path");
  EXPECT_EQ(import_error(""), "preds.csv: no prediction rows (expected img_path,c1,c2,c3,c4,c5 or img_path,class)");
  EXPECT_EQ(import_error("img_path,class\n\n"),
            "preds.csv: no prediction rows (expected img_path,c1,c2,c3,c4,c5 or img_path,class)");
  EXPECT_THAT(import_error("img_path,class\n" + ok_class + "img_path,class\n"), HasSubstr("line 3: unknown img_path"));
}

TEST(VisionImport, AMissingFileIsAnInputError) {
  EXPECT_THROW(read_vision_outputs("/nonexistent/preds.csv", dataset()), InputError);
}

} // namespace
} // namespace hazsim
