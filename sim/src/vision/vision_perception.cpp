#include "hazsim/vision/vision_perception.hpp"

#include "hazsim/core/paths.hpp"
#include "hazsim/perception/cross_validation.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/core/hash.hpp"
#include "hazsim/core/version.hpp"
#include "hazsim/vision/vision_import.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace hazsim {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::string_view kTruth = "mode"; // l_V is conditioned on the image's D̃

// Everything that determines a cache's content, one "name value" per line, hashed.
std::string inputs_key(const Dataset& dataset, const VisionRequest& request, const std::string& import_sha256) {
  std::string text = fmt::format("{} {}\ndataset {}\nfolds {}\ntruth {}\n", VisionCache::kFiletype,
                                 VisionCache::kVersion, dataset.source_sha256(), request.folds, kTruth);
  if (request.source == VisionSourceKind::surrogate) {
    text += fmt::format("source surrogate\nmodel {}\nlike {}\nseed {}\n", kVisionSurrogateModel, request.like,
                        request.seed);
    // Added with the test calibration: the train+val key text is unchanged, so caches made before
    // it stay valid under `--calibrate-on train+val`.
    if (request.calibrate_on == SurrogateCalibration::test) {
      text += "calibrated_on test\n";
    }
  } else {
    text += fmt::format("source import\nsha256 {}\n", import_sha256);
  }
  return sha256_bytes(text);
}

Provenance provenance_for(const Dataset& dataset, std::string key) {
  return Provenance{dataset.source_sha256(), "", std::string(build_info().git_revision), std::move(key)};
}

json metrics_json(const DangerMetrics& metrics) {
  return {{"top1", metrics.top1}, {"rmse", metrics.rmse}, {"off_by_1", metrics.off_by_one}};
}

// Fits the surrogate to the row on the calibration images and runs it on every image.
void fill_from_surrogate(const Dataset& dataset, const VisionRequest& request, VisionCache& cache) {
  const PaperMetrics& row = *request.like_row;
  const CalibrationImages images = calibration_images(dataset, request.calibrate_on);
  const MetricTarget target = metric_target(row);
  const SurrogateFit fit = fit_surrogate(images.view(), target, request.seed);
  const SurrogateParameters& p = fit.parameters;
  const std::string_view on = calibration_name(request.calibrate_on);
  for (std::size_t i = 0; i < dataset.images().size(); ++i) {
    const SurrogateOutput output = surrogate_output(dataset.images()[i].votes, p, request.seed, i);
    cache.prediction.push_back(static_cast<std::int8_t>(output.level));
    cache.confidence.push_back(output.confidence);
  }
  cache.source = "surrogate";
  cache.source_detail = fmt::format(
      "surrogate CNN (not a real network) like {}: sigma {:.4f}, lapse rate {:.4f}, temperature {:.4f}, smoothing {}; "
      "seed {}; calibrated to Table I's {} ({:.1f} / {:.2f} / {:.1f}) on the {} {} images",
      row.name, p.noise_sd, p.lapse_rate, p.temperature, p.smoothing, request.seed, row.name, row.top1_percent, row.rmse,
      row.off_by_one_percent, images.votes.size(), on);
  cache.source_parameters =
      json{{"model", kVisionSurrogateModel},
           {"like", row.name},
           {"target", {{"top1", target.top1}, {"rmse", target.rmse}, {"off_by_1", target.off_by_one}}},
           {"seed", request.seed},
           {"noise_sd", p.noise_sd},
           {"lapse_rate", p.lapse_rate},
           {"temperature", p.temperature},
           {"smoothing", p.smoothing},
           {"fit",
            {{"images", images.votes.size()}, {"splits", on}, {"expected", metrics_json(fit.expected)},
             {"misfit", fit.misfit}, {"mean_kl", fit.mean_kl}}}}
          .dump();
}

void fill_from_import(const Dataset& dataset, const VisionRequest& request, const std::string& text,
                      const std::string& sha256, VisionCache& cache) {
  ImportedVisionOutputs imported = parse_vision_outputs(text, request.import_file.string(), dataset);
  cache.prediction = std::move(imported.prediction);
  cache.confidence = std::move(imported.confidence);
  const std::string_view format = vision_import_format_name(imported.format);
  cache.source = "import";
  cache.source_detail = fmt::format("imported CNN outputs from {} (sha256 {}; {}{}; {} rows)",
                                    request.import_file.filename().string(), sha256, format,
                                    imported.format == VisionImportFormat::classes ? ", one-hot confidence" : "",
                                    imported.rows);
  cache.source_parameters = json{{"file", request.import_file.string()},
                                 {"sha256", sha256},
                                 {"format", format},
                                 {"rows", imported.rows}}
                                .dump();
}

} // namespace

CalibrationImages calibration_images(const Dataset& dataset, SurrogateCalibration on) {
  CalibrationImages images;
  for (std::size_t i = 0; i < dataset.images().size(); ++i) {
    const Image& image = dataset.images()[i];
    if ((image.split == Split::test) == (on == SurrogateCalibration::test)) {
      images.votes.push_back(image.votes);
      images.truth.push_back(image.mode);
      images.index.push_back(i);
    }
  }
  return images;
}

MetricTarget metric_target(const PaperMetrics& row) {
  return MetricTarget{row.top1_percent / 100, row.rmse, row.off_by_one_percent / 100};
}

StoredLikelihood vision_likelihood(const Dataset& dataset, std::span<const std::int8_t> prediction, int folds) {
  std::vector<std::uint32_t> scene_of_item;
  std::vector<int> truth, predicted;
  std::vector<bool> scene_seen(dataset.scenes().size(), false);
  std::size_t scenes = 0;
  for (std::size_t i = 0; i < dataset.images().size(); ++i) {
    const Image& image = dataset.images()[i];
    if (image.split == Split::test || prediction[i] == 0) {
      continue;
    }
    scene_of_item.push_back(image.scene_index);
    truth.push_back(image.mode);
    predicted.push_back(prediction[i]);
    if (!scene_seen[image.scene_index]) {
      scene_seen[image.scene_index] = true;
      ++scenes;
    }
  }
  if (scenes < static_cast<std::size_t>(std::max(folds, 2))) {
    throw UsageError(fmt::format("cannot cross-validate the vision likelihood with {} folds: only {} train+val images "
                                 "in {} scenes have a prediction (l_V is estimated on train+val; import their "
                                 "predictions, or lower --folds)",
                                 folds, truth.size(), scenes));
  }
  return stored_likelihood(
      cross_validate_fixed_predictions(scene_of_item, dataset.scenes().size(), truth, predicted, folds),
      std::string(kTruth));
}

Derived<VisionCache> reuse_or_build_vision_cache(const Dataset& dataset, const VisionRequest& request,
                                                 const fs::path& output, bool force) {
  std::string import_text, import_sha256;
  if (request.source == VisionSourceKind::import) {
    import_text = read_file(request.import_file);
    import_sha256 = sha256_bytes(import_text);
  } else if (!request.like_row) {
    throw std::logic_error("reuse_or_build_vision_cache: a surrogate request needs the Table I row it imitates");
  }
  const std::string key = inputs_key(dataset, request, import_sha256);
  return reuse_or_build(
      output, {VisionCache::kFiletype, VisionCache::kVersion}, key, force,
      [&](const fs::path& file) { return VisionCache::load(file, dataset.images().size()); },
      [&] {
        VisionCache cache;
        if (request.source == VisionSourceKind::surrogate) {
          fill_from_surrogate(dataset, request, cache);
        } else {
          fill_from_import(dataset, request, import_text, import_sha256, cache);
        }
        cache.likelihood = vision_likelihood(dataset, cache.prediction, request.folds);
        cache.provenance = provenance_for(dataset, key);
        return cache;
      },
      [](const VisionCache& cache, const fs::path& file) { cache.save(file); });
}

DangerMetrics vision_metrics(const Dataset& dataset, const VisionCache& cache, std::span<const std::size_t> images) {
  std::vector<int> predicted, truth;
  for (std::size_t i : images) {
    if (cache.has_prediction(i)) {
      predicted.push_back(cache.prediction[i]);
      truth.push_back(dataset.images()[i].mode);
    }
  }
  return danger_metrics(predicted, truth);
}

std::vector<std::size_t> images_without_prediction(const VisionCache& cache, std::span<const std::size_t> images) {
  std::vector<std::size_t> missing;
  for (std::size_t i : images) {
    if (!cache.has_prediction(i)) {
      missing.push_back(i);
    }
  }
  return missing;
}

void require_vision_predictions(const Dataset& dataset, const VisionCache& cache, std::span<const std::size_t> images,
                                std::string_view purpose) {
  const std::vector<std::size_t> missing = images_without_prediction(cache, images);
  if (!missing.empty()) {
    throw UsageError(fmt::format("{} needs a vision prediction for each of its {} images, but {} have none (first: "
                                 "{}); import predictions for them (hazsim perceive vision --import)",
                                 purpose, images.size(), missing.size(), dataset.images()[missing.front()].img_path));
  }
}

std::string vision_source_label(const VisionCache& cache) {
  if (!cache.is_surrogate()) {
    return "imported CNN outputs";
  }
  std::string like;
  if (!cache.source_parameters.empty()) {
    const json parameters = json::parse(cache.source_parameters, nullptr, false);
    if (parameters.is_object() && parameters.contains("like") && parameters["like"].is_string()) {
      like = parameters["like"].get<std::string>();
    }
  }
  return like.empty() ? "surrogate CNN" : "surrogate CNN like " + like;
}

void describe_vision_cache(CacheSources& sources, const VisionCache& cache, const std::filesystem::path& file) {
  sources.vision_cache = paths::portable(file);
  sources.vision_source = cache.source;
  sources.vision_label = vision_source_label(cache);
  sources.vision_detail = cache.source_detail;
  sources.vision_inputs_key = cache.provenance.inputs_key;
}

} // namespace hazsim
