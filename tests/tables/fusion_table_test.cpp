#include "hazsim/core/error.hpp"
#include "hazsim/tables/fusion_table.hpp"
#include "hazsim/tables/fusion_table_file.hpp"
#include "hazsim/tables/fusion_table_report.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/tables/paper_tables.hpp"
#include "hazsim/vision/vision_cache.hpp"
#include "hazsim/vision/vision_perception.hpp"

#include "synthetic_data.hpp"
#include "sim_fixtures.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hazsim {
namespace {

using ::testing::HasSubstr;

LikelihoodMatrix diagonal(double on_diagonal) { return testing::diagonal_likelihood(on_diagonal).mean; }

const FusionTableRow& row(const FusionTable& table, std::string_view modality) {
  for (const FusionTableRow& candidate : table.rows) {
    if (candidate.modality == modality) {
      return candidate;
    }
  }
  throw std::logic_error("no such row");
}

FusionTableSettings settings(int repeats, int max_words, std::uint64_t seed = 1) {
  FusionTableSettings s;
  s.repeats = repeats;
  s.max_words = max_words;
  s.seed = seed;
  return s;
}

TEST(FusionTable, HasTheIssuesRowsAndIsExactWhenEveryEstimateIsRight) {
  FusionTableInputs inputs;
  inputs.vision_likelihood = diagonal(0.6);
  inputs.language_likelihood = diagonal(0.4);
  for (int d = 1; d <= 5; ++d) {
    inputs.images.push_back({static_cast<std::size_t>(d), d, d, std::vector<int>(4, d)});
  }
  const FusionTable table = compute_fusion_table(inputs, settings(20, 10));
  ASSERT_EQ(table.rows.size(), 12u);
  EXPECT_EQ(table.rows[0].modality, "vision");
  EXPECT_EQ(table.rows[1].modality, "language");
  EXPECT_EQ(table.rows[2].modality, "VL-1");
  EXPECT_EQ(table.rows[11].modality, "VL-10");
  for (const FusionTableRow& r : table.rows) {
    EXPECT_EQ(r.per_repeat.size(), 20u);
    EXPECT_EQ(r.mean.top1, 1.0) << r.modality;
    EXPECT_EQ(r.mean.rmse, 0.0) << r.modality;
    EXPECT_EQ(r.sd.top1, 0.0) << r.modality;
  }
  // Four words per image: VL-5 … VL-10 say all four.
  EXPECT_EQ(row(table, "VL-4").images_short_of_words, 0u);
  EXPECT_EQ(row(table, "VL-5").images_short_of_words, 5u);
  EXPECT_EQ(row(table, "language").images_short_of_words, 0u);
  EXPECT_EQ(table.vision_map_differs, 0u);
}

TEST(FusionTable, MatchesAHandComputedPosteriorOnceEveryWordIsSaid) {
  // Vision says 2 (l_V diagonal 0.5), the image's words are 4, 4, 5 (l_L diagonal 0.4). With all
  // three words the order does not matter: weights ∝ l_V(2|d) l_L(4|d)² l_L(5|d)
  //   d=1: .125·.15²·.15   d=2: .5·.15²·.15   d=3: .125·.15³   d=4: .125·.4²·.15   d=5: .125·.15²·.4
  // → d=2: 1.6875e-3, d=4: 3.0e-3, d=5: 1.125e-3: the MAP is 4, truth 3 → error 1.
  FusionTableInputs inputs;
  inputs.vision_likelihood = diagonal(0.5);
  inputs.language_likelihood = diagonal(0.4);
  inputs.images.push_back({0, 3, 2, {4, 4, 5}});
  const FusionTable table = compute_fusion_table(inputs, settings(50, 4));
  for (const char* modality : {"VL-3", "VL-4"}) {
    const FusionTableRow& r = row(table, modality);
    EXPECT_EQ(r.mean.top1, 0.0);
    EXPECT_EQ(r.mean.rmse, 1.0);
    EXPECT_EQ(r.mean.off_by_one, 1.0);
    EXPECT_EQ(r.sd.rmse, 0.0);
  }
  EXPECT_EQ(row(table, "vision").mean.rmse, 1.0);
  EXPECT_EQ(row(table, "VL-4").images_short_of_words, 1u);
  // One word: 4 w.p. 2/3 (error 1), 5 w.p. 1/3 (error 2), so the language row's top-1 is 0 and its
  // squared error averages 2 over many draws.
  const FusionTableRow& language = row(table, "language");
  EXPECT_EQ(language.mean.top1, 0.0);
  EXPECT_GT(language.sd.rmse, 0.0);
  double squared = 0;
  for (const DangerMetrics& m : language.per_repeat) {
    EXPECT_TRUE(m.rmse == 1.0 || m.rmse == 2.0);
    squared += m.rmse * m.rmse;
  }
  EXPECT_NEAR(squared / 50, 2.0, 0.6);
}

TEST(FusionTable, RowsOfARepeatArePairedOnTheSameWords) {
  // An uninformative vision likelihood: VL-1 is then decided by the language word alone, which
  // must be the very word the language row scored, in every repeat.
  FusionTableInputs inputs;
  inputs.vision_likelihood = LikelihoodMatrix::uniform();
  inputs.language_likelihood = diagonal(0.5);
  for (std::size_t i = 0; i < 30; ++i) {
    inputs.images.push_back({i * 7, 1 + static_cast<int>(i % 5), 3, {1, 2, 3, 4, 5}});
  }
  const FusionTable table = compute_fusion_table(inputs, settings(40, 3));
  for (std::size_t r = 0; r < 40; ++r) {
    EXPECT_EQ(row(table, "VL-1").per_repeat[r].top1, row(table, "language").per_repeat[r].top1);
    EXPECT_EQ(row(table, "VL-1").per_repeat[r].rmse, row(table, "language").per_repeat[r].rmse);
  }
  EXPECT_GT(row(table, "language").sd.top1, 0.0);
}

TEST(FusionTable, IsReproducibleOnAnyNumberOfThreadsAndDiffersAcrossSeeds) {
  FusionTableInputs inputs;
  inputs.vision_likelihood = diagonal(0.45);
  inputs.language_likelihood = diagonal(0.35);
  for (std::size_t i = 0; i < 40; ++i) {
    std::vector<int> words;
    for (int w = 0; w < 12; ++w) {
      words.push_back(1 + static_cast<int>((i * 3 + static_cast<std::size_t>(w) * 7) % 5));
    }
    inputs.images.push_back({i, 1 + static_cast<int>(i % 5), 1 + static_cast<int>((i + 1) % 5), words});
  }
  auto rmse_of = [](const FusionTable& table) {
    std::vector<double> values;
    for (const FusionTableRow& r : table.rows) {
      for (const DangerMetrics& m : r.per_repeat) {
        values.push_back(m.rmse);
      }
    }
    return values;
  };
#ifdef _OPENMP
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const std::vector<double> serial = rmse_of(compute_fusion_table(inputs, settings(64, 10)));
  omp_set_num_threads(std::max(3, threads));
  const std::vector<double> parallel = rmse_of(compute_fusion_table(inputs, settings(64, 10)));
  omp_set_num_threads(threads);
  EXPECT_EQ(serial, parallel);
#endif
  EXPECT_EQ(rmse_of(compute_fusion_table(inputs, settings(64, 10))), rmse_of(compute_fusion_table(inputs, settings(64, 10))));
  EXPECT_NE(rmse_of(compute_fusion_table(inputs, settings(64, 10, 1))), rmse_of(compute_fusion_table(inputs, settings(64, 10, 2))));
}

TEST(FusionTable, AnImageWithoutWordsFallsBackToThePriorInTheLanguageRow) {
  FusionTableInputs inputs;
  inputs.images.push_back({0, 4, 2, {}});
  FusionTableSettings s = settings(3, 2);
  s.fusion.prior = {0.1, 0.1, 0.1, 0.6, 0.1};
  const FusionTable table = compute_fusion_table(inputs, s);
  EXPECT_EQ(row(table, "language").mean.top1, 1.0);
  EXPECT_EQ(row(table, "language").images_short_of_words, 1u);
  EXPECT_EQ(row(table, "vision").mean.rmse, 2.0);
  // Uniform l_V: the fused MAP is the prior's.
  EXPECT_EQ(row(table, "VL-2").mean.top1, 1.0);
  EXPECT_EQ(table.vision_map_differs, 1u);
}

TEST(FusionTable, RefusesBadSettingsAndInputs) {
  FusionTableInputs inputs;
  inputs.images.push_back({0, 3, 3, {3}});
  EXPECT_THROW(compute_fusion_table(inputs, settings(0, 2)), std::invalid_argument);
  EXPECT_THROW(compute_fusion_table(inputs, settings(2, 0)), std::invalid_argument);
  FusionTableSettings zero_prior = settings(2, 2);
  zero_prior.fusion.prior = {0, 0.25, 0.25, 0.25, 0.25};
  EXPECT_THROW(compute_fusion_table(inputs, zero_prior), std::invalid_argument);
  inputs.images[0].vision = 0;
  EXPECT_THROW(compute_fusion_table(inputs, settings(2, 2)), std::invalid_argument);
}

TEST(FusionTable, TakesTheTestImagesAndTheirUsableWordsFromTheCaches) {
  testing::TempDir dir;
  const Dataset dataset = testing::synthetic_dataset();
  // Word w0 is out of vocabulary; the others predict the annotator's rating.
  const LanguageCache language = testing::synthetic_language_cache(
      dataset, [](const KeywordTuple& tuple) { return tuple.text == "w0" ? 0 : tuple.rating; });
  VisionRequest request;
  request.like_row = table_one_row(request.like);
  request.folds = 3;
  VisionCache vision = reuse_or_build_vision_cache(dataset, request, dir / "v.h5", false).content;
  const FusionTableInputs inputs = fusion_table_inputs(dataset, vision, language);
  const std::vector<std::size_t> test = images_of_split(dataset, Split::test);
  ASSERT_EQ(inputs.images.size(), test.size());
  for (std::size_t k = 0; k < test.size(); ++k) {
    const FusionTableImage& image = inputs.images[k];
    EXPECT_EQ(image.image, test[k]);
    EXPECT_EQ(image.truth, dataset.images()[test[k]].mode);
    EXPECT_EQ(image.vision, vision.prediction[test[k]]);
    ASSERT_EQ(image.words.size(), 5u); // 6 keywords, one unusable
    EXPECT_EQ(image.words[0], dataset.keywords_of(test[k])[1].rating);
  }
  vision.prediction[test.back()] = 0;
  EXPECT_THROW(fusion_table_inputs(dataset, vision, language), UsageError);
}

TEST(FusionTable, TemperedRowsWithExponentOneAreTheVlRowsAndLeaveTheOthersAlone) {
  FusionTableInputs inputs;
  inputs.vision_likelihood = diagonal(0.45);
  inputs.language_likelihood = diagonal(0.35);
  for (std::size_t i = 0; i < 40; ++i) {
    std::vector<int> words;
    for (std::size_t w = 0; w < 3 + i % 9; ++w) { // some images short of words
      words.push_back(1 + static_cast<int>((i * 5 + w * 3) % 5));
    }
    inputs.images.push_back({i, 1 + static_cast<int>(i % 5), 1 + static_cast<int>((i + 2) % 5), words});
  }
  const FusionTable plain = compute_fusion_table(inputs, settings(30, 10));
  FusionTableSettings ones = settings(30, 10);
  ones.tempered_alpha.assign(20, 1.0);
  const FusionTable tempered = compute_fusion_table(inputs, ones);
  ASSERT_EQ(tempered.rows.size(), plain.rows.size() + 10);
  for (std::size_t r = 0; r < plain.rows.size(); ++r) {
    EXPECT_EQ(tempered.rows[r].modality, plain.rows[r].modality);
    for (std::size_t k = 0; k < 30; ++k) {
      EXPECT_EQ(tempered.rows[r].per_repeat[k].rmse, plain.rows[r].per_repeat[k].rmse);
      EXPECT_EQ(tempered.rows[r].per_repeat[k].top1, plain.rows[r].per_repeat[k].top1);
    }
  }
  for (int m = 1; m <= 10; ++m) {
    const FusionTableRow& vl = row(tempered, fmt::format("VL-{}", m));
    const FusionTableRow& vlt = row(tempered, fmt::format("VLt-{}", m));
    EXPECT_EQ(vlt.words, m);
    EXPECT_EQ(vlt.alpha, 1.0);
    EXPECT_EQ(vlt.images_short_of_words, vl.images_short_of_words);
    for (std::size_t k = 0; k < 30; ++k) {
      EXPECT_EQ(vlt.per_repeat[k].rmse, vl.per_repeat[k].rmse) << m;
      EXPECT_EQ(vlt.per_repeat[k].top1, vl.per_repeat[k].top1) << m;
      EXPECT_EQ(vlt.per_repeat[k].off_by_one, vl.per_repeat[k].off_by_one) << m;
    }
  }
  const CacheSources sources = testing::table_sources("surrogate", "s", "d", "SVM-rbf", "train");
  EXPECT_EQ(fusion_table_csv(tempered, sources).starts_with(fusion_table_csv(plain, sources)), true);
}

TEST(FusionTable, TemperedRowsUseTheExponentOfTheWordsSaid) {
  // Vision says 2 (l_V diagonal 0.5); the words are 4, 4, 5 (l_L diagonal 0.4). Plain fusion of
  // all three gives the MAP 4 (see MatchesAHandComputedPosterior…). With α = 0.2 the words weigh
  // (Π l_L)^0.2: d=2: .5·(.15²·.15)^.2, d=4: .125·(.4²·.15)^.2 → 2 wins, the truth (2) is hit.
  FusionTableInputs inputs;
  inputs.vision_likelihood = diagonal(0.5);
  inputs.language_likelihood = diagonal(0.4);
  inputs.images.push_back({0, 2, 2, {4, 4, 5}});
  FusionTableSettings s = settings(5, 4);
  s.tempered_alpha = {1.0, 1.0, 0.2}; // only K = 3 exponents: rows VLt-1 … VLt-3
  const FusionTable table = compute_fusion_table(inputs, s);
  EXPECT_EQ(row(table, "VL-3").mean.top1, 0.0);
  EXPECT_EQ(row(table, "VLt-3").mean.top1, 1.0);
  EXPECT_EQ(row(table, "VLt-3").alpha, 0.2);
  EXPECT_THROW(row(table, "VLt-4"), std::logic_error);
  s.tempered_alpha = {1.0, 0.0};
  EXPECT_THROW(compute_fusion_table(inputs, s), std::invalid_argument);
}

TEST(FusionTableReport, CsvHasTheIssuesHeaderAndEveryFormNamesASurrogate) {
  FusionTableInputs inputs;
  inputs.vision_likelihood = diagonal(0.5);
  inputs.language_likelihood = diagonal(0.4);
  inputs.images.push_back({0, 3, 3, {3, 2}});
  inputs.images.push_back({1, 5, 4, {5, 5, 5}});
  const FusionTable table = compute_fusion_table(inputs, settings(10, 3));
  const CacheSources surrogate = testing::table_sources("surrogate", "surrogate CNN like VGG-13", "detail", "SVM-rbf", "train");
  const std::string csv = fusion_table_csv(table, surrogate);
  EXPECT_TRUE(csv.starts_with("modality,words,alpha,top1_mean,top1_sd,rmse_mean,rmse_sd,off1_mean,off1_sd,paper_top1,"
                              "paper_rmse,paper_off1,images_short_of_words,vision_source\n"
                              "vision,0,1,50,0,0.707106781186547")); // every digit of the RMSE
  EXPECT_EQ(testing::line_count(csv), 1 + 2 + 3);
  EXPECT_THAT(fusion_table_text(table, surrogate), HasSubstr("surrogate CNN like VGG-13 — a SURROGATE, not a real CNN"));
  EXPECT_THAT(fusion_table_markdown(table, surrogate), HasSubstr("vision from a SURROGATE CNN"));
  const CacheSources imported = testing::table_sources("import", "imported CNN outputs", "detail", "SVM-rbf", "train");
  EXPECT_THAT(fusion_table_text(table, imported), ::testing::Not(HasSubstr("SURROGATE")));
  EXPECT_THAT(fusion_table_text(table, surrogate), HasSubstr("VL-2"));

  testing::TempDir dir;
  save_fusion_table(dir / "t.h5", table, surrogate, Provenance{"a", "b", "c", "d"});
  const h5::Node file = h5::Node::open_file(dir / "t.h5");
  h5::require_layout(file, kFusionTableFiletype, kFusionTableVersion);
  EXPECT_EQ(file.string_attribute("vision_source"), "surrogate");
  EXPECT_EQ(file.read_shaped<double>("per_repeat", {5, 10, 3}).size(), 150u);
  const auto paper = file.read_shaped<double>("paper", {5, 3});
  EXPECT_NEAR(paper[0], 0.475, 1e-12); // vision: Table III's 47.5 %
  EXPECT_NEAR(paper[4 * 3 + 1], 1.27, 1e-12); // VL-3's RMSE
  EXPECT_EQ(file.read_strings("modality")[4], "VL-3");
}

} // namespace
} // namespace hazsim
