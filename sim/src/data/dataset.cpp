#include "hazsim/data/dataset.hpp"

#include "hazsim/io/atomic_file.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/io/h5.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace hazsim {
namespace fs = std::filesystem;

namespace {

// The largest vote count of one level of one image that a dataset may hold.
constexpr int kMostVotes = 1'000'000;

// "image 7 (Movie/Scene/key)": the row, and where the image sits in the original pickle.
std::string image_place(std::size_t index, const Image& image) {
  return "image " + std::to_string(index) + " (" + image.movie + "/" + image.scene + "/" + image.key + ")";
}

void check_image(const Image& image, std::size_t index, std::string_view origin) {
  auto fail = [&](const std::string& problem) { throw InputError(origin, image_place(index, image), problem); };
  if (image.movie.empty() || image.scene.empty() || image.img_path.empty()) {
    fail("empty movie, scene or img_path");
  }
  if (std::any_of(image.votes.begin(), image.votes.end(), [](int v) { return v < 0; })) {
    fail("negative vote count");
  }
  // Votes count annotators; the bound keeps every sum of an image's votes within an int (found by
  // the long fuzz campaign: two counts of 2³¹ − 1 overflowed the total).
  if (std::any_of(image.votes.begin(), image.votes.end(), [](int v) { return v > kMostVotes; })) {
    fail(fmt::format("a vote count above {} (votes count annotators)", kMostVotes));
  }
  if (std::accumulate(image.votes.begin(), image.votes.end(), 0) <= 0) {
    fail("no votes");
  }
  if (!is_danger_level(image.mode)) {
    fail("mode " + std::to_string(image.mode) + " is not a danger level 1..5");
  }
  if (!std::isfinite(image.entropy) || !std::isfinite(image.median)) {
    fail("entropy or median is not finite");
  }
}

} // namespace

Dataset Dataset::from_records(std::vector<Image> images, std::vector<KeywordTuple> keywords,
                              std::string source_sha256, std::string_view origin) {
  if (images.empty()) {
    throw InputError(origin, "", "the dataset has no images");
  }
  Dataset dataset;
  std::map<std::pair<std::string, std::string>, std::uint32_t> scene_index;
  for (std::size_t i = 0; i < images.size(); ++i) {
    Image& image = images[i];
    check_image(image, i, origin);
    if (!dataset.image_by_path_.emplace(image.img_path, i).second) {
      throw InputError(origin, image_place(i, image), "duplicate img_path '" + image.img_path + "'");
    }
    auto [it, added] = scene_index.emplace(std::pair(image.movie, image.scene),
                                           static_cast<std::uint32_t>(dataset.scenes_.size()));
    if (added) {
      dataset.scenes_.push_back(Scene{image.movie, image.scene, image.split});
    } else if (dataset.scenes_[it->second].split != image.split) {
      throw InputError(origin, image_place(i, image),
                       "scene " + dataset.scenes_[it->second].id() + " is in both " +
                           std::string(split_name(dataset.scenes_[it->second].split)) + " and " +
                           std::string(split_name(image.split)));
    }
    image.scene_index = it->second;
  }
  for (std::size_t k = 0; k < keywords.size(); ++k) {
    const KeywordTuple& tuple = keywords[k];
    const std::string place = "keyword " + std::to_string(k);
    if (tuple.image >= images.size()) {
      throw InputError(origin, place, "image index " + std::to_string(tuple.image) + " out of range");
    }
    if (!is_danger_level(tuple.rating)) {
      throw InputError(origin, place, "rating " + std::to_string(tuple.rating) + " is not 1..5");
    }
  }
  // Grouping by image makes an image's keywords one contiguous span.
  std::stable_sort(keywords.begin(), keywords.end(),
                   [](const KeywordTuple& a, const KeywordTuple& b) { return a.image < b.image; });
  dataset.keyword_begin_.assign(images.size() + 1, 0);
  for (const KeywordTuple& tuple : keywords) {
    ++dataset.keyword_begin_[tuple.image + 1];
  }
  std::partial_sum(dataset.keyword_begin_.begin(), dataset.keyword_begin_.end(), dataset.keyword_begin_.begin());
  dataset.images_ = std::move(images);
  dataset.keywords_ = std::move(keywords);
  dataset.source_sha256_ = std::move(source_sha256);
  return dataset;
}

std::span<const KeywordTuple> Dataset::keywords_of(std::size_t image) const {
  return std::span<const KeywordTuple>(keywords_).subspan(keyword_begin_[image],
                                                         keyword_begin_[image + 1] - keyword_begin_[image]);
}

std::optional<std::size_t> Dataset::find_image(std::string_view img_path) const {
  auto it = image_by_path_.find(std::string(img_path));
  if (it == image_by_path_.end()) {
    return std::nullopt;
  }
  return it->second;
}

void Dataset::save(const fs::path& path) const {
  AtomicFile output(path);
  {
    const h5::Node file = h5::Node::create_file(output.temporary_path());
    h5::stamp_layout(file, kFiletype, kVersion);
    file.set_attribute("source_sha256", source_sha256_);
    file.set_attribute("levels", std::int64_t{kDangerLevels});

    const std::size_t n = images_.size();
    std::vector<std::string> movie(n), scene(n), key(n), img_path(n);
    std::vector<std::uint8_t> split(n);
    std::vector<std::int32_t> votes(n * kDangerLevels), mode(n);
    std::vector<double> entropy(n), median(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Image& image = images_[i];
      movie[i] = image.movie;
      scene[i] = image.scene;
      key[i] = image.key;
      img_path[i] = image.img_path;
      split[i] = static_cast<std::uint8_t>(image.split);
      std::copy(image.votes.begin(), image.votes.end(), votes.begin() + static_cast<std::ptrdiff_t>(i * kDangerLevels));
      mode[i] = image.mode;
      entropy[i] = image.entropy;
      median[i] = image.median;
    }
    const h5::Node group = file.create_group("images");
    group.write_strings("movie", movie);
    group.write_strings("scene", scene);
    group.write_strings("key", key);
    group.write_strings("img_path", img_path);
    group.write("split", split);
    group.set_attribute("split_names", "train,val,test");
    group.write("votes", votes, {n, static_cast<hsize_t>(kDangerLevels)});
    group.write("mode", mode);
    group.write("entropy", entropy);
    group.write("median", median);

    const std::size_t m = keywords_.size();
    std::vector<std::int32_t> keyword_image(m), rating(m);
    std::vector<std::string> text(m);
    for (std::size_t k = 0; k < m; ++k) {
      keyword_image[k] = static_cast<std::int32_t>(keywords_[k].image);
      text[k] = keywords_[k].text;
      rating[k] = keywords_[k].rating;
    }
    const h5::Node tuples = file.create_group("keywords");
    tuples.write("image", keyword_image);
    tuples.write_strings("text", text);
    tuples.write("rating", rating);
  }
  output.commit();
}

Dataset Dataset::load(const fs::path& path) {
  const h5::Node file = h5::open_layout(path, kFiletype, kVersion);
  const h5::Node group = file.group("images");
  const std::vector<std::string> movie = group.read_strings("movie");
  const std::size_t n = movie.size();
  const std::vector<hsize_t> column{n};
  auto strings = [&](std::string_view name) {
    std::vector<std::string> values = group.read_strings(name);
    if (values.size() != n) {
      group.fail(name, std::to_string(values.size()) + " rows, expected " + std::to_string(n));
    }
    return values;
  };
  const std::vector<std::string> scene = strings("scene");
  const std::vector<std::string> key = strings("key");
  const std::vector<std::string> img_path = strings("img_path");
  const auto split = group.read_shaped<std::uint8_t>("split", column);
  const auto votes = group.read_shaped<std::int32_t>("votes", {n, static_cast<hsize_t>(kDangerLevels)});
  const auto mode = group.read_shaped<std::int32_t>("mode", column);
  const auto entropy = group.read_shaped<double>("entropy", column);
  const auto median = group.read_shaped<double>("median", column);

  std::vector<Image> images(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (split[i] >= kSplitCount) {
      group.fail("split", "row " + std::to_string(i) + ": unknown split code " + std::to_string(split[i]));
    }
    Image& image = images[i];
    image.movie = movie[i];
    image.scene = scene[i];
    image.key = key[i];
    image.img_path = img_path[i];
    image.split = static_cast<Split>(split[i]);
    std::copy_n(votes.begin() + static_cast<std::ptrdiff_t>(i * kDangerLevels), kDangerLevels, image.votes.begin());
    image.mode = mode[i];
    image.entropy = entropy[i];
    image.median = median[i];
  }

  const h5::Node tuples = file.group("keywords");
  const auto keyword_image = tuples.read<std::int32_t>("image");
  const std::size_t m = keyword_image.size();
  const auto text = tuples.read_strings("text");
  const auto rating = tuples.read_shaped<std::int32_t>("rating", {m});
  if (text.size() != m) {
    tuples.fail("text", std::to_string(text.size()) + " rows, expected " + std::to_string(m));
  }
  std::vector<KeywordTuple> keywords(m);
  for (std::size_t k = 0; k < m; ++k) {
    if (keyword_image[k] < 0) {
      tuples.fail("image", "row " + std::to_string(k) + ": negative image index");
    }
    keywords[k] = KeywordTuple{static_cast<std::uint32_t>(keyword_image[k]), text[k], rating[k]};
  }
  return from_records(std::move(images), std::move(keywords), file.string_attribute("source_sha256"),
                      path.string());
}

std::vector<std::size_t> images_of_split(const Dataset& dataset, Split split) {
  std::vector<std::size_t> images;
  for (std::size_t i = 0; i < dataset.images().size(); ++i) {
    if (dataset.images()[i].split == split) {
      images.push_back(i);
    }
  }
  return images;
}

} // namespace hazsim
