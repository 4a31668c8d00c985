// Table II kept as a file (language_table_file.hpp) and reused while its inputs key is unchanged
// (reuse_or_build_language_table in language_table.hpp).

#include "hazsim/core/error.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/tables/language_table.hpp"
#include "hazsim/tables/language_table_file.hpp"

#include "language_test_data.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

namespace hazsim {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::SyntheticLanguageFiles;
using testing::TempDir;

// Two quick models: the key and the file do not depend on how many rows there are.
const std::vector<std::string> kModels{"1-NN", "LR"};

LanguageTable two_row_table() {
  LanguageTable table;
  table.rows = {{"1-NN", DangerMetrics{60, 0.25, 1.5, 0.75}, 0.125, "hazsim k-NN"},
                {"LR", DangerMetrics{60, 0.5, 1.0 / 3, 0.9}, 2.5, "liblinear -s 0, one-vs-rest"}};
  table.counts = {LanguageSplitCounts{224, 192, 32, 160}, LanguageSplitCounts{112, 96, 16, 80},
                  LanguageSplitCounts{84, 72, 12, 60}};
  table.provenance = Provenance{"data", "vectors", "revision", "key"};
  table.inputs = R"({"content":"test"})";
  return table;
}

void expect_same_rows(const std::vector<LanguageTableRow>& a, const std::vector<LanguageTableRow>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t r = 0; r < a.size(); ++r) {
    EXPECT_EQ(a[r].model, b[r].model);
    EXPECT_EQ(a[r].metrics.count, b[r].metrics.count);
    EXPECT_EQ(a[r].metrics.top1, b[r].metrics.top1); // exact: the table is read back, not rounded
    EXPECT_EQ(a[r].metrics.rmse, b[r].metrics.rmse);
    EXPECT_EQ(a[r].metrics.off_by_one, b[r].metrics.off_by_one);
    EXPECT_EQ(a[r].seconds, b[r].seconds);
    EXPECT_EQ(a[r].solver, b[r].solver);
  }
}

TEST(LanguageTableFile, SavedTablesReadBackBitForBit) {
  TempDir dir;
  const LanguageTable table = two_row_table();
  save_language_table(dir / "t.h5", table);
  const LanguageTable loaded = load_language_table(dir / "t.h5");
  expect_same_rows(loaded.rows, table.rows);
  for (std::size_t s = 0; s < table.counts.size(); ++s) {
    EXPECT_EQ(loaded.counts[s].tuples, table.counts[s].tuples);
    EXPECT_EQ(loaded.counts[s].used, table.counts[s].used);
  }
  EXPECT_EQ(loaded.provenance.inputs_key, "key");
  EXPECT_EQ(loaded.provenance.embeddings_sha256, "vectors");
  EXPECT_EQ(loaded.inputs, table.inputs);
  EXPECT_EQ(language_table_text(loaded.rows), language_table_text(table.rows));
}

TEST(LanguageTableFile, BadFilesAreRefusedNamingTheObject) {
  TempDir dir;
  const auto refused = [&](const LanguageTable& table, const std::string& expected) {
    save_language_table(dir / "bad.h5", table);
    try {
      load_language_table(dir / "bad.h5");
      ADD_FAILURE() << "accepted a table that should be refused: " << expected;
    } catch (const InputError& error) {
      EXPECT_THAT(error.what(), HasSubstr(expected));
    }
  };
  LanguageTable unknown = two_row_table();
  unknown.rows[1].model = "LDA";
  refused(unknown, "unknown model 'LDA'");
  LanguageTable twice = two_row_table();
  twice.rows[1].model = "1-NN";
  refused(twice, "appears twice");
  LanguageTable out_of_range = two_row_table();
  out_of_range.rows[0].metrics.top1 = 1.5;
  refused(out_of_range, "/metrics");
  LanguageTable inconsistent = two_row_table();
  inconsistent.counts[2].used = 59;
  refused(inconsistent, "/split_counts");
  LanguageTable other_test_set = two_row_table();
  other_test_set.rows[0].metrics.count = 7;
  refused(other_test_set, "/test_tuples");
  LanguageTable empty = two_row_table();
  empty.rows.clear();
  refused(empty, "holds no rows");

  testing::write_text(dir / "text.h5", "not HDF5");
  EXPECT_THROW(load_language_table(dir / "text.h5"), InputError);
  {
    const h5::Node file = h5::Node::create_file(dir / "other.h5");
    h5::stamp_layout(file, "hazsim-fusion-table", 1);
  }
  EXPECT_THROW(load_language_table(dir / "other.h5"), InputError);
}

TEST(LanguageTableKey, ChangesWithEveryInputButNotWithSpeedSettings) {
  const ClassifierSettings base;
  const std::string key = language_table_inputs_key("data", "vectors", kModels, base);
  EXPECT_EQ(language_table_inputs_key("data", "vectors", kModels, base), key);
  ClassifierSettings seeded = base;
  seeded.seed = 2;
  const std::vector<std::string> reordered{"LR", "1-NN"};
  const std::vector<std::string> fewer{"LR"};
  const std::set<std::string> keys{key,
                                   language_table_inputs_key("other", "vectors", kModels, base),
                                   language_table_inputs_key("data", "other", kModels, base),
                                   language_table_inputs_key("data", "vectors", kModels, seeded),
                                   language_table_inputs_key("data", "vectors", reordered, base),
                                   language_table_inputs_key("data", "vectors", fewer, base)};
  EXPECT_EQ(keys.size(), 6u);
  ClassifierSettings faster = base;
  faster.svm_cache_mb = 5;        // speed only
  faster.probabilities = true;    // the table fits without them whatever is asked
  EXPECT_EQ(language_table_inputs_key("data", "vectors", kModels, faster), key);
  EXPECT_THAT(language_table_inputs("data", "vectors", kModels, base), HasSubstr("\"hazsim-language-table 2\""));
}

TEST(LanguageTableKey, NamesTheLinearSvmSolverSoThatTablesOfTheOtherAreNotReused) {
  const std::vector<std::string> models{"LR", "SVM-linear"};
  ClassifierSettings libsvm, liblinear;
  libsvm.linear_svm_solver = LinearSvmSolver::libsvm;
  liblinear.linear_svm_solver = LinearSvmSolver::liblinear;
  EXPECT_NE(language_table_inputs_key("data", "vectors", models, libsvm),
            language_table_inputs_key("data", "vectors", models, liblinear));
  EXPECT_THAT(language_table_inputs("data", "vectors", models, liblinear),
              AllOf(HasSubstr("\"linear_svm_solver\":\"liblinear\""), HasSubstr("L2R_L1LOSS_SVC_DUAL")));
  EXPECT_THAT(language_table_inputs("data", "vectors", models, libsvm),
              AllOf(HasSubstr("\"linear_svm_solver\":\"libsvm\""), HasSubstr("libsvm "), Not(HasSubstr("L2R_L1LOSS"))));
}

TEST(LanguageTableReuse, RowsRecordTheirSolverAndEachSolverHasItsOwnTable) {
  SyntheticLanguageFiles files;
  const fs::path directory = files.directory / "perception";
  const std::vector<std::string> models{"LR", "SVM-linear"};
  ClassifierSettings libsvm, liblinear;
  libsvm.linear_svm_solver = LinearSvmSolver::libsvm;
  liblinear.linear_svm_solver = LinearSvmSolver::liblinear;
  const Derived<LanguageTable> by_libsvm =
      reuse_or_build_language_table(files.dataset, files.store_file, models, libsvm, directory, false);
  ASSERT_EQ(by_libsvm.content.rows.size(), 2u);
  EXPECT_EQ(by_libsvm.content.rows[1].solver, "libsvm C-SVC, one-vs-one");
  EXPECT_EQ(by_libsvm.content.rows[0].solver, "liblinear -s 0, one-vs-rest");
  const Derived<LanguageTable> by_liblinear =
      reuse_or_build_language_table(files.dataset, files.store_file, models, liblinear, directory, false);
  EXPECT_TRUE(by_liblinear.rebuilt) << "a libsvm table must not stand for a liblinear one";
  EXPECT_EQ(by_liblinear.content.rows[1].solver, "liblinear -s 3, one-vs-one");
  // The solver is stored in the file and shown in the printed and Markdown tables.
  const LanguageTable loaded = load_language_table(language_table_files(directory).file);
  EXPECT_EQ(loaded.rows[1].solver, "liblinear -s 3, one-vs-one");
  EXPECT_THAT(loaded.inputs, HasSubstr("\"linear_svm_solver\":\"liblinear\""));
  EXPECT_THAT(read_file(language_table_files(directory).markdown), HasSubstr("| liblinear -s 3, one-vs-one |"));
  EXPECT_THAT(language_table_text(loaded.rows), HasSubstr("liblinear -s 3, one-vs-one"));
  EXPECT_FALSE(reuse_or_build_language_table(files.dataset, files.store_file, models, liblinear, directory, false).rebuilt);
  EXPECT_TRUE(reuse_or_build_language_table(files.dataset, files.store_file, models, libsvm, directory, false).rebuilt);
}

TEST(LanguageTableReuse, MeasuredOnceThenReusedUntilAnInputChanges) {
  SyntheticLanguageFiles files;
  const fs::path directory = files.directory / "perception";
  const ClassifierSettings settings;
  const Derived<LanguageTable> first =
      reuse_or_build_language_table(files.dataset, files.store_file, kModels, settings, directory, false);
  EXPECT_TRUE(first.rebuilt);
  ASSERT_EQ(first.content.rows.size(), 2u);
  const LanguageTableFiles written = language_table_files(directory);
  EXPECT_EQ(written.file, directory / "language_table.h5");
  EXPECT_EQ(first.content.provenance.inputs_key,
            language_table_inputs_key(files.dataset.source_sha256(), "synthetic-vectors", kModels, settings));
  const std::string csv = read_file(written.csv);
  const std::string markdown = read_file(written.markdown);

  // Nothing changed: the file is reused, and the CSV and Markdown are written again from it.
  fs::remove(written.csv);
  fs::remove(written.markdown);
  const Derived<LanguageTable> again =
      reuse_or_build_language_table(files.dataset, files.store_file, kModels, settings, directory, false);
  EXPECT_FALSE(again.rebuilt);
  expect_same_rows(again.content.rows, first.content.rows);
  EXPECT_EQ(read_file(written.csv), csv);
  EXPECT_EQ(read_file(written.markdown), markdown);

  ClassifierSettings faster = settings;
  faster.svm_cache_mb = 3;
  EXPECT_FALSE(reuse_or_build_language_table(files.dataset, files.store_file, kModels, faster, directory, false).rebuilt);
  EXPECT_TRUE(reuse_or_build_language_table(files.dataset, files.store_file, kModels, settings, directory, true).rebuilt)
      << "--force";

  ClassifierSettings seeded = settings;
  seeded.seed = 5;
  EXPECT_TRUE(reuse_or_build_language_table(files.dataset, files.store_file, kModels, seeded, directory, false).rebuilt);
  EXPECT_TRUE(reuse_or_build_language_table(files.dataset, files.store_file, kModels, settings, directory, false).rebuilt);
  const std::vector<std::string> more{"1-NN", "3-NN", "LR"};
  EXPECT_TRUE(reuse_or_build_language_table(files.dataset, files.store_file, more, settings, directory, false).rebuilt);

  // Other word vectors (another source hash) and another dataset make the table stale.
  const fs::path other_store = files.directory / "other.h5";
  EmbeddingStore::save(other_store, testing::synthetic_embeddings(), EmbeddingSource{"other", "glove-text", "other-hash"});
  EXPECT_TRUE(reuse_or_build_language_table(files.dataset, other_store, more, settings, directory, false).rebuilt);
  EXPECT_FALSE(reuse_or_build_language_table(files.dataset, other_store, more, settings, directory, false).rebuilt);
  const Dataset other_dataset = Dataset::from_records(files.dataset.images(), files.dataset.keywords(), "other-data",
                                                      "another dataset");
  EXPECT_TRUE(reuse_or_build_language_table(other_dataset, other_store, more, settings, directory, false).rebuilt);

  // A damaged file is measured again and replaced.
  testing::write_text(directory / "language_table.h5", "damaged");
  const Derived<LanguageTable> repaired =
      reuse_or_build_language_table(other_dataset, other_store, more, settings, directory, false);
  EXPECT_TRUE(repaired.rebuilt);
  EXPECT_NO_THROW(load_language_table(written.file));
}

} // namespace
} // namespace hazsim
