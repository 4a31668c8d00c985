// Tempered fusion: fitting α_k by K-fold (tempering_fit), the tempering file (tempering.hpp) and
// its staleness (tempering_build).

#include "hazsim/core/error.hpp"
#include "hazsim/core/rng.hpp"
#include "hazsim/fusion/tempering.hpp"
#include "hazsim/tables/tempering_choice.hpp"
#include "hazsim/tables/tempering_build.hpp"
#include "hazsim/tables/tempering_fit.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/tables/paper_tables.hpp"
#include "hazsim/perception/cross_validation.hpp"
#include "hazsim/vision/vision_perception.hpp"

#include "synthetic_data.hpp"
#include "sim_fixtures.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hazsim {
namespace {

using ::testing::HasSubstr;

LikelihoodMatrix diagonal(double on_diagonal) { return testing::diagonal_likelihood(on_diagonal).mean; }

// An estimate drawn from column `level` of a likelihood.
int draw_from(const LikelihoodMatrix& likelihood, int level, RandomStream& stream) {
  const double u = stream.uniform();
  double cumulative = 0;
  for (int i = 1; i < kDangerLevels; ++i) {
    cumulative += likelihood(i, level);
    if (u < cumulative) {
      return i;
    }
  }
  return kDangerLevels;
}

// Images whose danger d is uniform, known for sure (votes all on d), y_V drawn from l_V(·|d) and
// words drawn from l_L(·|d): `independent` words each drawn anew, each repeated `copies` times.
// The likelihoods are the generating ones in every fold, so the exact posterior is
// l_V · Π over the *independent* words of l_L · p, and the right exponent for k said words is
// (independent words among them) / k.
TemperingInputs synthetic_inputs(int images, int independent, int copies, std::uint64_t seed = 5) {
  const LikelihoodMatrix vision = diagonal(0.45), language = diagonal(0.4);
  TemperingInputs inputs;
  constexpr int kFolds = 3;
  inputs.vision_likelihood.assign(kFolds, vision);
  inputs.language_likelihood.assign(kFolds, language);
  for (int i = 0; i < images; ++i) {
    RandomStream stream(seed, RandomPurpose::test, static_cast<std::uint64_t>(i));
    const int level = 1 + static_cast<int>(stream.below(5));
    TemperingImage image;
    image.image = static_cast<std::size_t>(i);
    image.fold = i % kFolds;
    image.truth[static_cast<std::size_t>(level - 1)] = 1;
    image.vision = draw_from(vision, level, stream);
    for (int w = 0; w < independent; ++w) {
      const int word = draw_from(language, level, stream);
      image.words.insert(image.words.end(), static_cast<std::size_t>(copies), word);
    }
    inputs.images.push_back(std::move(image));
  }
  return inputs;
}

TemperingSettings settings(int max_words, int draws = 4) {
  TemperingSettings s;
  s.max_words = max_words;
  s.draws = draws;
  return s;
}

TEST(TemperingFit, DuplicatedWordsGiveAnExponentOfOneOverTheirNumber) {
  // Every word an image says is a copy of its one independent word: k said words carry the
  // evidence of one, so α_k ≈ 1/k.
  const TemperingInputs inputs = synthetic_inputs(6000, 1, 4);
  const std::vector<TemperedWords> rows = fit_tempering(inputs, settings(10, 2));
  ASSERT_EQ(rows.size(), 4u); // no image has more than 4 words
  for (const TemperedWords& row : rows) {
    SCOPED_TRACE(row.words);
    EXPECT_NEAR(row.alpha, 1.0 / row.words, 0.12 / row.words);
    EXPECT_EQ(row.images, 6000u);
    EXPECT_EQ(row.samples, 12000u);
    EXPECT_LE(row.log_loss, row.log_loss_at_one);
    EXPECT_NEAR(row.log_loss, tempering_log_loss(inputs, settings(10, 2), row.words, row.alpha), 1e-12);
  }
  EXPECT_NEAR(rows[0].log_loss, rows[0].log_loss_at_one, 1e-3); // one word: plain fusion is right
  EXPECT_GT(rows[3].log_loss_at_one - rows[3].log_loss, 0.05);   // four copies: counted four times
}

TEST(TemperingFit, IndependentWordsNeedNoTempering) {
  const TemperingInputs inputs = synthetic_inputs(5000, 6, 1);
  const std::vector<TemperedWords> rows = fit_tempering(inputs, settings(6, 3));
  ASSERT_EQ(rows.size(), 6u);
  for (const TemperedWords& row : rows) {
    EXPECT_NEAR(row.alpha, 1.0, 0.12) << row.words;
  }
}

TEST(TemperingFit, PairsOfCopiesHalveTheWeight) {
  // Three independent words, each said twice: k = 6 words carry 3 words' evidence (α = ½).
  const TemperingInputs inputs = synthetic_inputs(6000, 3, 2);
  const std::vector<TemperedWords> rows = fit_tempering(inputs, settings(6, 2));
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_NEAR(rows[5].alpha, 0.5, 0.06);
  EXPECT_LT(rows[5].alpha, rows[0].alpha);
}

TEST(TemperingFit, ScoresOnlyImagesWithEnoughWordsAndIsTheSameOnAnyThreads) {
  TemperingInputs inputs = synthetic_inputs(300, 5, 1);
  for (std::size_t i = 0; i < inputs.images.size(); i += 3) {
    inputs.images[i].words.resize(2); // a third of the images say only two words
  }
  const std::vector<TemperedWords> rows = fit_tempering(inputs, settings(20, 5));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[1].images, 300u);
  EXPECT_EQ(rows[2].images, 200u);
  EXPECT_EQ(rows[2].samples, 1000u);
#ifdef _OPENMP
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const std::vector<TemperedWords> serial = fit_tempering(inputs, settings(20, 5));
  omp_set_num_threads(std::max(3, threads));
  const std::vector<TemperedWords> parallel = fit_tempering(inputs, settings(20, 5));
  omp_set_num_threads(threads);
  for (std::size_t k = 0; k < serial.size(); ++k) {
    EXPECT_EQ(serial[k].alpha, parallel[k].alpha);
    EXPECT_EQ(serial[k].log_loss, parallel[k].log_loss);
  }
#endif
  TemperingSettings other_seed = settings(20, 5);
  other_seed.seed = 2;
  EXPECT_NE(fit_tempering(inputs, other_seed)[2].log_loss, rows[2].log_loss);
}

TEST(TemperingFit, RefusesWhatItCannotFit) {
  TemperingInputs inputs = synthetic_inputs(10, 2, 1);
  EXPECT_THROW(fit_tempering(inputs, settings(0)), std::invalid_argument);
  EXPECT_THROW(fit_tempering(inputs, settings(3, 0)), std::invalid_argument);
  TemperingSettings interval = settings(3);
  interval.alpha_min = 2;
  interval.alpha_max = 1;
  EXPECT_THROW(fit_tempering(inputs, interval), std::invalid_argument);
  EXPECT_THROW(tempering_log_loss(inputs, settings(5), 3, 1.0), std::invalid_argument); // nobody has 3 words
  TemperingInputs bad_fold = inputs;
  bad_fold.images[0].fold = 3;
  EXPECT_THROW(fit_tempering(bad_fold, settings(3)), std::invalid_argument);
  for (TemperingImage& image : inputs.images) {
    image.words.clear();
  }
  EXPECT_THROW(fit_tempering(inputs, settings(3)), UsageError);
}

// The synthetic dataset with its caches: word w0 out of vocabulary, the others predicting their
// annotator's rating; a surrogate vision cache.
struct SyntheticCaches {
  testing::TempDir dir;
  Dataset dataset = testing::synthetic_dataset();
  LanguageCache language = testing::synthetic_language_cache(
      dataset, [](const KeywordTuple& tuple) { return tuple.text == "w0" ? 0 : tuple.rating; });
  VisionCache vision;
  SyntheticCaches() {
    VisionRequest request;
    request.like_row = table_one_row(request.like);
    request.folds = 3;
    vision = reuse_or_build_vision_cache(dataset, request, dir / "v.h5", false).content;
  }
};

TEST(TemperingInputs, TrainAndValImagesWithOutOfFoldWordsAndLeaveOneFoldOutLikelihoods) {
  SyntheticCaches caches;
  const TemperingInputs inputs = tempering_inputs(caches.dataset, caches.vision, caches.language);
  ASSERT_EQ(inputs.images.size(), 9u * 8u); // 9 train+val scenes of 8 images
  EXPECT_EQ(inputs.images_without_vision, 0u);
  EXPECT_EQ(inputs.images_without_words, 0u);
  const auto& per_fold = caches.language.likelihood.per_fold;
  ASSERT_EQ(inputs.language_likelihood.size(), per_fold.size());
  for (const TemperingImage& image : inputs.images) {
    const Image& source = caches.dataset.images()[image.image];
    EXPECT_NE(source.split, Split::test);
    EXPECT_EQ(image.vision, caches.vision.prediction[image.image]);
    ASSERT_EQ(image.words.size(), 5u);
    EXPECT_EQ(image.words[0], caches.dataset.keywords_of(image.image)[1].rating);
    EXPECT_EQ(image.truth, pmf_from_votes(source.votes));
  }
  for (int f = 0; f < static_cast<int>(per_fold.size()); ++f) {
    EXPECT_EQ(inputs.language_likelihood[static_cast<std::size_t>(f)].row_major(),
              mean_over_folds(per_fold, caches.language.likelihood.counts, f).row_major());
  }
  // l_V without fold f: the vision confusion of the other folds' images, recounted.
  std::vector<ConfusionCounts> counts(per_fold.size(), ConfusionCounts{});
  for (const TemperingImage& image : inputs.images) {
    ++counts[static_cast<std::size_t>(image.fold)][static_cast<std::size_t>(image.vision - 1)]
            [static_cast<std::size_t>(caches.dataset.images()[image.image].mode - 1)];
  }
  std::vector<LikelihoodMatrix> matrices;
  for (const ConfusionCounts& c : counts) {
    matrices.push_back(normalise_columns(c));
  }
  EXPECT_EQ(inputs.vision_likelihood[1].row_major(), mean_over_folds(matrices, counts, 1).row_major());
  // Without out-of-fold predictions the fit refuses.
  LanguageCache stripped = caches.language;
  stripped.cv_prediction.clear();
  EXPECT_THROW(tempering_inputs(caches.dataset, caches.vision, stripped), InputError);
}

TEST(TemperingFile, RoundTripsAndRefusesBadContent) {
  SyntheticCaches caches;
  const TemperingInputs inputs = tempering_inputs(caches.dataset, caches.vision, caches.language);
  CacheSources sources;
  describe_vision_cache(sources, caches.vision, "v.h5");
  describe_language_cache(sources, caches.language, "l.h5");
  const FusionTempering made = make_tempering(caches.dataset, inputs, sources, "vectors", settings(3, 5));
  ASSERT_EQ(made.max_words(), 3);
  made.save(caches.dir / "t.h5");
  const FusionTempering loaded = FusionTempering::load(caches.dir / "t.h5");
  EXPECT_EQ(loaded.alphas(), made.alphas());
  ASSERT_EQ(loaded.rows.size(), 3u);
  EXPECT_EQ(loaded.rows[2].log_loss, made.rows[2].log_loss);
  EXPECT_EQ(loaded.rows[2].log_loss_at_one, made.rows[2].log_loss_at_one);
  EXPECT_EQ(loaded.rows[2].images, made.rows[2].images);
  EXPECT_EQ(loaded.folds, 3);
  EXPECT_EQ(loaded.fit_images, 72u);
  EXPECT_EQ(loaded.images_without_vision, inputs.images_without_vision);
  EXPECT_EQ(loaded.images_without_words, inputs.images_without_words);
  EXPECT_EQ(loaded.sources.vision_cache, "v.h5");
  EXPECT_EQ(loaded.sources.language_cache, "l.h5");
  EXPECT_FALSE(loaded.sources.has_tempering());
  EXPECT_EQ(loaded.settings.draws, 5);
  EXPECT_EQ(loaded.settings.fusion.prior, made.settings.fusion.prior);
  EXPECT_EQ(loaded.sources.vision_source, "surrogate");
  EXPECT_EQ(loaded.sources.vision_inputs_key, caches.vision.provenance.inputs_key);
  EXPECT_EQ(loaded.sources.language_inputs_key, "synthetic-language");
  EXPECT_EQ(loaded.provenance.inputs_key,
            tempering_inputs_key(caches.vision.provenance.inputs_key, "synthetic-language", settings(3, 5)));
  EXPECT_EQ(loaded.provenance.embeddings_sha256, "vectors");
  EXPECT_EQ(loaded.alpha_for(2), made.rows[1].alpha);
  EXPECT_EQ(loaded.alpha_for(0), 1.0);
  EXPECT_THROW(loaded.alpha_for(4), UsageError);
  EXPECT_THROW(loaded.alpha_for(-1), std::invalid_argument);
  EXPECT_EQ(loaded.mismatch(caches.vision.provenance.inputs_key, caches.language.provenance.inputs_key, 1e-3), "");
  EXPECT_THAT(loaded.mismatch(caches.vision.provenance.inputs_key, caches.language.provenance.inputs_key, 1e-4), HasSubstr("likelihood floor"));
  VisionCache other = caches.vision;
  other.provenance.inputs_key = "another";
  EXPECT_THAT(loaded.mismatch(other.provenance.inputs_key, caches.language.provenance.inputs_key, 1e-3), HasSubstr("another vision cache"));
  EXPECT_THROW(choose_tempering((caches.dir / "t.h5").string(), other, caches.language, 1e-3), InputError);
  EXPECT_EQ(choose_tempering((caches.dir / "t.h5").string(), caches.vision, caches.language, 1e-3).tempering->alphas(),
            made.alphas());

  FusionTempering outside = made;
  outside.rows[1].alpha = 3; // beyond α_max
  outside.save(caches.dir / "bad.h5");
  EXPECT_THROW(FusionTempering::load(caches.dir / "bad.h5"), InputError);
  FusionTempering gap = made;
  gap.rows.erase(gap.rows.begin());
  gap.save(caches.dir / "gap.h5");
  EXPECT_THROW(FusionTempering::load(caches.dir / "gap.h5"), InputError); // k must start at 1
  EXPECT_THROW(FusionTempering::load(caches.dir / "v.h5"), InputError);   // another layout
}

const DerivedFileLayout kTemperingLayout{FusionTempering::kFiletype, FusionTempering::kVersion};

TEST(TemperingFile, IsRefittedExactlyWhenItsInputsChange) {
  SyntheticCaches caches;
  const auto file = caches.dir / "results" / "fusion_tempering.h5";
  const Derived<FusionTempering> first =
      reuse_or_build_tempering(caches.dataset, caches.vision, "v.h5", caches.language, "l.h5", settings(4, 3), file, false);
  EXPECT_TRUE(first.rebuilt);
  EXPECT_EQ(recorded_inputs_key(file, kTemperingLayout), first.content.provenance.inputs_key);
  const Derived<FusionTempering> again =
      reuse_or_build_tempering(caches.dataset, caches.vision, "v.h5", caches.language, "l.h5", settings(4, 3), file, false);
  EXPECT_FALSE(again.rebuilt);
  EXPECT_EQ(again.content.alphas(), first.content.alphas());
  EXPECT_TRUE(reuse_or_build_tempering(caches.dataset, caches.vision, "v.h5", caches.language, "l.h5", settings(4, 3),
                                       file, true)
                  .rebuilt);
  EXPECT_TRUE(reuse_or_build_tempering(caches.dataset, caches.vision, "v.h5", caches.language, "l.h5", settings(4, 4),
                                       file, false)
                  .rebuilt);
  LanguageCache relabelled = caches.language;
  relabelled.provenance.inputs_key = "another-language";
  EXPECT_TRUE(reuse_or_build_tempering(caches.dataset, caches.vision, "v.h5", relabelled, "l.h5", settings(4, 4), file,
                                       false)
                  .rebuilt);
  // Every setting is in the key.
  std::set<std::string> keys;
  std::vector<TemperingSettings> variants(7, settings(4, 3));
  variants[1].max_words = 5;
  variants[2].draws = 4;
  variants[3].seed = 9;
  variants[4].fusion.likelihood_floor = 1e-4;
  variants[5].fusion.prior = {0.1, 0.2, 0.3, 0.2, 0.2};
  variants[6].alpha_max = 3;
  for (const TemperingSettings& s : variants) {
    keys.insert(tempering_inputs_key("v", "l", s));
  }
  EXPECT_EQ(keys.size(), variants.size());
  EXPECT_NE(tempering_inputs_key("v", "l", settings(4, 3)), tempering_inputs_key("w", "l", settings(4, 3)));
  EXPECT_FALSE(recorded_inputs_key(caches.dir / "none.h5", kTemperingLayout));
}

} // namespace
} // namespace hazsim
