// `hazsim perceive language` and `hazsim perceive word` on the synthetic word world (fast), and
// their refusals.

#include "hazsim/io/text_file.hpp"

#include "language_test_data.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
using testing::line_count;
using testing::expect_one_line_error;
using testing::run_hazsim;
using testing::SyntheticLanguageFiles;

struct CliWorld {
  SyntheticLanguageFiles files;
  std::string cache = (files.directory / "results" / "perception" / "language_cache.h5").string();
  std::vector<std::string> environment{"HAZSIM_RESULTS=" + (files.directory / "results").string()};

  std::vector<std::string> inputs(std::vector<std::string> arguments) const {
    arguments.insert(arguments.end(), {"--dataset", files.dataset_file.string(), "--store", files.store_file.string()});
    return arguments;
  }
  ProcessResult run(const std::vector<std::string>& arguments) const { return run_hazsim(inputs(arguments), environment); }
};

TEST(CliPerceiveLanguage, BuildsOnceThenIsUpToDateAndRebuildsWhenAParameterChanges) {
  CliWorld world;
  const ProcessResult built = world.run({"perceive", "language", "--folds", "3"});
  ASSERT_EQ(built.exit_status, 0) << built.standard_error;
  EXPECT_THAT(built.standard_output, HasSubstr("built in"));
  EXPECT_THAT(built.standard_output, HasSubstr("rows whose largest entry is on the diagonal: 5 of 5"));
  EXPECT_TRUE(std::filesystem::exists(world.cache));
  const ProcessResult again = world.run({"perceive", "language", "--folds", "3"});
  ASSERT_EQ(again.exit_status, 0) << again.standard_error;
  EXPECT_THAT(again.standard_output, HasSubstr("up to date"));
  const ProcessResult changed = world.run({"perceive", "language", "--folds", "4"});
  ASSERT_EQ(changed.exit_status, 0) << changed.standard_error;
  EXPECT_THAT(changed.standard_output, HasSubstr("built in"));
  const ProcessResult forced = world.run({"perceive", "language", "--folds", "4", "--force"});
  EXPECT_THAT(forced.standard_output, HasSubstr("built in"));
}

TEST(CliPerceiveLanguage, WordsFromTheCachedModelAndUnknownWordsRefused) {
  CliWorld world;
  ASSERT_EQ(world.run({"perceive", "language", "--folds", "3"}).exit_status, 0);
  const ProcessResult words = world.run({"perceive", "word", "d5w0", " D1W1", "d2w0 d2w1"});
  ASSERT_EQ(words.exit_status, 0) << words.standard_error;
  EXPECT_THAT(words.standard_output, HasSubstr("SVM-rbf trained on train"));
  EXPECT_THAT(words.standard_output, ::testing::ContainsRegex("\nd5w0 +5 "));
  EXPECT_THAT(words.standard_output, ::testing::ContainsRegex("\nd1w1 +1 "));
  EXPECT_THAT(words.standard_output, ::testing::ContainsRegex("\nd2w0 d2w1 \\(mean of its words\\) +2 "));
  const ProcessResult unknown = world.run({"perceive", "word", "d5w0", "xyzzy"});
  expect_one_line_error(unknown, "unknown word 'xyzzy'");
  EXPECT_EQ(unknown.standard_output, ""); // nothing printed for the known word either
}

TEST(CliPerceiveLanguage, TableWritesCsvAndMarkdown) {
  CliWorld world;
  const ProcessResult table = world.run({"perceive", "language", "--table"});
  ASSERT_EQ(table.exit_status, 0) << table.standard_error;
  EXPECT_THAT(table.standard_output, HasSubstr("Table II"));
  EXPECT_THAT(table.standard_output, HasSubstr("SVM-rbf"));
  const auto directory = world.files.directory / "results" / "perception";
  const std::string csv = read_file(directory / "language_table.csv");
  EXPECT_THAT(csv, StartsWith("model,top1,rmse,off_by_1,paper_top1,paper_rmse,paper_off_by_1,solver\n1-NN,"));
  EXPECT_EQ(line_count(csv), 9);
  EXPECT_THAT(read_file(directory / "language_table.md"), HasSubstr("| SVM-linear |"));
  EXPECT_TRUE(std::filesystem::exists(directory / "language_table.h5"));
  EXPECT_THAT(table.standard_output, ::testing::ContainsRegex("\nSVM-linear .* liblinear -s 3, one-vs-one\n"));

  // Nothing changed: the stored table is printed again and the CSV rewritten from it.
  std::filesystem::remove(directory / "language_table.csv");
  const ProcessResult again = world.run({"perceive", "language", "--table", "--svm-cache-mb", "5"}); // speed only
  ASSERT_EQ(again.exit_status, 0) << again.standard_error;
  EXPECT_THAT(again.standard_output, StartsWith("language table: " + (directory / "language_table.h5").string() +
                                                " up to date (inputs key "));
  const auto table_of = [](const std::string& output) {
    const auto begin = output.find("training tuples");
    return output.substr(begin, output.find("\nwrote ") - begin);
  };
  EXPECT_EQ(table_of(again.standard_output), table_of(table.standard_output));
  EXPECT_EQ(read_file(directory / "language_table.csv"), csv);
  const ProcessResult reseeded = world.run({"perceive", "language", "--table", "--seed", "2"});
  EXPECT_THAT(reseeded.standard_output, Not(HasSubstr("up to date")));
  const ProcessResult forced = world.run({"perceive", "language", "--table", "--seed", "2", "--force"});
  EXPECT_THAT(forced.standard_output, Not(HasSubstr("up to date")));
  EXPECT_THAT(world.run({"perceive", "language", "--table", "--seed", "2"}).standard_output, HasSubstr("up to date"));

  // libsvm's SVM-linear is another table: measured, not taken for the liblinear one.
  const ProcessResult libsvm = world.run({"perceive", "language", "--table", "--seed", "2", "--linear-solver", "libsvm"});
  ASSERT_EQ(libsvm.exit_status, 0) << libsvm.standard_error;
  EXPECT_THAT(libsvm.standard_output, Not(HasSubstr("up to date")));
  EXPECT_THAT(libsvm.standard_output, ::testing::ContainsRegex("\nSVM-linear .* libsvm C-SVC, one-vs-one\n"));
}

TEST(CliPerceiveLanguage, BadRequestsAreOneLineErrors) {
  CliWorld world;
  expect_one_line_error(world.run({"perceive", "language", "--model", "SVM-sigmoid"}), "unknown model 'SVM-sigmoid'");
  expect_one_line_error(world.run({"perceive", "language", "--truth", "median"}), "--truth");
  expect_one_line_error(world.run({"perceive", "language", "--train-on", "test"}), "--train-on");
  expect_one_line_error(world.run({"perceive", "language", "--folds", "40"}), "scene folds");
  EXPECT_EQ(world.run({"perceive", "language", "--folds", "1"}).exit_status, 2); // CLI11's range check
  EXPECT_EQ(world.run({"perceive", "language", "--table", "--linear-solver", "svmlight"}).exit_status, 2);
  expect_one_line_error(world.run({"perceive", "language", "--linear-solver", "libsvm"}), "--table"); // table only
  expect_one_line_error(world.run({"perceive", "word", "d1w0"}), "no language cache");
  expect_one_line_error(run_hazsim({"perceive", "language", "--dataset", world.files.dataset_file.string(), "--store",
                                    (world.files.directory / "none.h5").string()},
                                   world.environment),
                        "none.h5");
  EXPECT_FALSE(std::filesystem::exists(world.cache)); // no partial output
}

TEST(CliPerceiveLanguage, AStaleCacheIsRefusedByPerceiveWord) {
  CliWorld world;
  ASSERT_EQ(world.run({"perceive", "language", "--folds", "3"}).exit_status, 0);
  // Other word vectors (another source hash) make the cache stale.
  const auto other_store = world.files.directory / "other.h5";
  EmbeddingStore::save(other_store, testing::synthetic_embeddings(), EmbeddingSource{"other", "glove-text", "other-hash"});
  const ProcessResult stale = run_hazsim({"perceive", "word", "d1w0", "--dataset", world.files.dataset_file.string(),
                                          "--store", other_store.string()},
                                         world.environment);
  expect_one_line_error(stale, "stale");
}

} // namespace
} // namespace hazsim
