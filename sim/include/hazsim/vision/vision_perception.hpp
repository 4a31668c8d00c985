#pragma once
//! \file vision_perception.hpp
//! Building the vision perception cache (vision_cache.hpp) from one of its two sources — a real
//! CNN's outputs imported from CSV (vision_import.hpp), or the calibrated surrogate fitted to a
//! row of Table I on train+val (vision_surrogate_fit.hpp) — with the vision likelihood l_V
//! cross-validated over the scenes of train+val by the code the language likelihood uses.
//! A cache is rebuilt only when its inputs key (dataset, source, parameters) changes.

#include "hazsim/core/enum_text.hpp"
#include "hazsim/data/dataset.hpp"
#include "hazsim/io/derived_file.hpp"
#include "hazsim/perception/cache_sources.hpp"
#include "hazsim/perception/metrics.hpp"
#include "hazsim/vision/vision_cache.hpp"
#include "hazsim/vision/vision_surrogate.hpp"
#include "hazsim/vision/vision_surrogate_fit.hpp"

#include <cstdint>
#include <optional>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

//! Where the vision estimates come from.
enum class VisionSourceKind { surrogate, import };

//! The images whose votes the surrogate's expected metrics are matched to the Table I row on.
//! Table I is a test-set table: the paper's networks scored those numbers on the 101 test images,
//! and the surrogate stands for such a network on exactly those images, so matching its expected
//! behaviour there is the faithful default (only the row's three numbers and the test images' votes
//! are used, never a prediction). `train_and_val` matches them on the 901 train+val images instead,
//! which makes the surrogate stronger on test than the paper's network (fewer hard images there).
enum class SurrogateCalibration { test, train_and_val };

//! "test" or "train+val".
inline const EnumText<SurrogateCalibration> kCalibrationWords{{SurrogateCalibration::test, "test"},
                                                             {SurrogateCalibration::train_and_val, "train+val"}};
inline std::string_view calibration_name(SurrogateCalibration on) { return kCalibrationWords.name(on); }
inline std::optional<SurrogateCalibration> parse_calibration(std::string_view text) { return kCalibrationWords.parse(text); }

//! What `hazsim perceive vision` was asked to build.
struct VisionRequest {
  VisionSourceKind source = VisionSourceKind::surrogate;
  std::string like = "VGG-13";        //!< surrogate: the Table I row to imitate, as asked (in the inputs key)
  std::optional<PaperMetrics> like_row; //!< surrogate: that row's published metrics (tables/paper_tables.hpp)
  std::uint64_t seed = 1;             //!< surrogate: the noise seed
  SurrogateCalibration calibrate_on = SurrogateCalibration::test; //!< surrogate: where the row is matched
  std::filesystem::path import_file;  //!< import: the CSV file
  int folds = 9;                      //!< K of the K-fold likelihood
};

//! The cache for `request` at `output` (io/derived_file.hpp): reused when the file there records
//! the same inputs key (and `force` is false), else built and written atomically. Throws
//! UsageError for folds that cannot be made, InputError for a bad import file; a surrogate request
//! needs its `like_row`.
Derived<VisionCache> reuse_or_build_vision_cache(const Dataset& dataset, const VisionRequest& request,
                                                 const std::filesystem::path& output, bool force);

//! The votes, ground truths and dataset indices of the images a surrogate is calibrated on.
struct CalibrationImages {
  std::vector<DangerVotes> votes;
  std::vector<int> truth;
  std::vector<std::uint64_t> index;
  SurrogateFitImages view() const { return {votes, truth, index}; }
};
CalibrationImages calibration_images(const Dataset& dataset, SurrogateCalibration on);

//! The fit's target: a published row's metrics as fractions.
MetricTarget metric_target(const PaperMetrics& row);

//! l_V: the confusion of `prediction` against D̃ over the train+val images that have a prediction
//! (prediction 0 = none), by scene folds (cross_validate_fixed_predictions).
StoredLikelihood vision_likelihood(const Dataset& dataset, std::span<const std::int8_t> prediction, int folds);

//! Metrics of the cached y_V against D̃ over those of `images` that have a prediction.
DangerMetrics vision_metrics(const Dataset& dataset, const VisionCache& cache, std::span<const std::size_t> images);

//! Those of `images` without a prediction.
std::vector<std::size_t> images_without_prediction(const VisionCache& cache, std::span<const std::size_t> images);

//! Refuses (UsageError) to run `purpose` when an image it needs has no vision prediction: the
//! message counts them and names the first.
void require_vision_predictions(const Dataset& dataset, const VisionCache& cache, std::span<const std::size_t> images,
                                std::string_view purpose);

//! "surrogate CNN like VGG-13" or "imported CNN outputs": how tables and plots name the source.
std::string vision_source_label(const VisionCache& cache);

//! Fills the vision half of `sources`: the cache read from `file`.
void describe_vision_cache(CacheSources& sources, const VisionCache& cache, const std::filesystem::path& file);

} // namespace hazsim
