#include "hazsim/fusion/tempering.hpp"

#include "hazsim/core/paths.hpp"
#include "hazsim/fusion/fusion_settings_io.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/io/atomic_file.hpp"
#include "hazsim/io/h5.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hazsim {

double FusionTempering::alpha_for(int words) const {
  if (words < 0) {
    throw std::invalid_argument("alpha_for: a negative number of words");
  }
  if (words == 0) {
    return 1.0;
  }
  if (words > max_words()) {
    throw UsageError(fmt::format("the fusion tempering{} has exponents for 1 … {} words, not {}: refit with "
                                 "`hazsim perceive tempering --max-words {}`",
                                 provenance.inputs_key.empty() ? "" : " (" + provenance.inputs_key.substr(0, 12) + "…)",
                                 max_words(), words, words));
  }
  return rows[static_cast<std::size_t>(words - 1)].alpha;
}

std::vector<double> FusionTempering::alphas() const {
  std::vector<double> values;
  for (const TemperedWords& row : rows) {
    values.push_back(row.alpha);
  }
  return values;
}

std::string FusionTempering::mismatch(const std::string& vision_inputs_key, const std::string& language_inputs_key,
                                      double likelihood_floor) const {
  if (sources.vision_inputs_key != vision_inputs_key) {
    return fmt::format("fitted on another vision cache (inputs key {}…, this one is {}…)",
                       sources.vision_inputs_key.substr(0, 12), vision_inputs_key.substr(0, 12));
  }
  if (sources.language_inputs_key != language_inputs_key) {
    return fmt::format("fitted on another language cache (inputs key {}…, this one is {}…)",
                       sources.language_inputs_key.substr(0, 12), language_inputs_key.substr(0, 12));
  }
  if (settings.fusion.likelihood_floor != likelihood_floor) {
    return fmt::format("fitted with likelihood floor {:g}, not {:g}", settings.fusion.likelihood_floor,
                       likelihood_floor);
  }
  return "";
}

void FusionTempering::save(const std::filesystem::path& path) const {
  std::vector<std::int32_t> words;
  std::vector<std::int64_t> images, samples;
  std::vector<double> alpha, loss, loss_at_one;
  for (const TemperedWords& row : rows) {
    words.push_back(row.words);
    alpha.push_back(row.alpha);
    loss.push_back(row.log_loss);
    loss_at_one.push_back(row.log_loss_at_one);
    images.push_back(static_cast<std::int64_t>(row.images));
    samples.push_back(static_cast<std::int64_t>(row.samples));
  }
  AtomicFile output(path);
  {
    const h5::Node file = h5::Node::create_file(output.temporary_path());
    h5::stamp_layout(file, kFiletype, kVersion);
    write_provenance(file, provenance);
    file.set_attribute("folds", static_cast<std::int64_t>(folds));
    file.set_attribute("draws", static_cast<std::int64_t>(settings.draws));
    file.set_attribute("seed", static_cast<std::int64_t>(settings.seed));
    file.set_attribute("max_words_requested", static_cast<std::int64_t>(settings.max_words));
    file.set_attribute("prior_name", settings.prior_name);
    file.set_attribute("alpha_min", settings.alpha_min);
    file.set_attribute("alpha_max", settings.alpha_max);
    file.set_attribute("fit_images", static_cast<std::int64_t>(fit_images));
    file.set_attribute("images_without_vision", static_cast<std::int64_t>(images_without_vision));
    file.set_attribute("images_without_words", static_cast<std::int64_t>(images_without_words));
    write_cache_sources(file, sources);
    write_fusion_settings(file, settings.fusion);
    file.write("words", words);
    file.write("alpha", alpha);
    file.write("log_loss", loss);
    file.write("log_loss_at_one", loss_at_one);
    file.write("images", images);
    file.write("samples", samples);
  }
  output.commit();
}

FusionTempering FusionTempering::load(const std::filesystem::path& path) {
  const h5::Node file = h5::open_layout(path, kFiletype, kVersion);
  FusionTempering tempering;
  tempering.provenance = read_provenance(file);
  tempering.folds = static_cast<int>(file.int_attribute("folds"));
  TemperingSettings& settings = tempering.settings;
  settings.draws = static_cast<int>(file.int_attribute("draws"));
  settings.seed = static_cast<std::uint64_t>(file.int_attribute("seed"));
  settings.max_words = static_cast<int>(file.int_attribute("max_words_requested"));
  settings.fusion = read_fusion_settings(file);
  settings.prior_name = file.string_attribute("prior_name");
  settings.alpha_min = file.double_attribute("alpha_min");
  settings.alpha_max = file.double_attribute("alpha_max");
  tempering.fit_images = static_cast<std::size_t>(file.int_attribute("fit_images"));
  tempering.images_without_vision = static_cast<std::size_t>(file.int_attribute("images_without_vision"));
  tempering.images_without_words = static_cast<std::size_t>(file.int_attribute("images_without_words"));
  tempering.sources = read_cache_sources(file);

  std::vector<hsize_t> shape;
  const auto words = file.read<std::int32_t>("words", &shape);
  if (shape.size() != 1 || words.empty()) {
    file.fail("words", "must be a non-empty one-dimensional dataset");
  }
  const hsize_t k = words.size();
  const auto alpha = file.read_shaped<double>("alpha", {k});
  const auto loss = file.read_shaped<double>("log_loss", {k});
  const auto loss_at_one = file.read_shaped<double>("log_loss_at_one", {k});
  const auto images = file.read_shaped<std::int64_t>("images", {k});
  const auto samples = file.read_shaped<std::int64_t>("samples", {k});
  if (!(settings.alpha_min > 0 && settings.alpha_min < settings.alpha_max && std::isfinite(settings.alpha_max))) {
    file.fail("", "attributes alpha_min and alpha_max do not bound an interval of positive exponents");
  }
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (words[i] != static_cast<std::int32_t>(i + 1)) {
      file.fail("words", fmt::format("row {}: {} words, expected {} (rows are k = 1 … K in order)", i, words[i], i + 1));
    }
    if (!(alpha[i] >= settings.alpha_min && alpha[i] <= settings.alpha_max)) {
      file.fail("alpha", fmt::format("row {}: {} is outside the fitted interval [{:g}, {:g}]", i, alpha[i],
                                     settings.alpha_min, settings.alpha_max));
    }
    if (!std::isfinite(loss[i]) || !std::isfinite(loss_at_one[i]) || images[i] < 1 || samples[i] < 1) {
      file.fail("log_loss", fmt::format("row {}: a loss that is not finite, or no image behind it", i));
    }
    tempering.rows.push_back({words[i], alpha[i], loss[i], loss_at_one[i], static_cast<std::size_t>(images[i]),
                              static_cast<std::size_t>(samples[i])});
  }
  return tempering;
}

void describe_tempering(CacheSources& sources, const FusionTempering& tempering, const std::filesystem::path& file) {
  sources.tempering_file = paths::portable(file);
  sources.tempering_inputs_key = tempering.provenance.inputs_key;
  sources.tempering_note.clear();
}

void observe_tempered(DangerPosterior& posterior, const LikelihoodMatrix& vision_likelihood, int vision,
                      const LikelihoodMatrix& language_likelihood, std::span<const int> words, double alpha) {
  if (vision != 0) {
    posterior.observe(vision_likelihood, vision);
  }
  for (int word : words) {
    posterior.observe(language_likelihood, word, alpha);
  }
}

} // namespace hazsim
