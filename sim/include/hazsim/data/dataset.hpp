#pragma once
//! \file dataset.hpp
//! The hazardous-environment dataset (images, their votes and splits, the annotators' keyword
//! tuples) as imported into hazsim's HDF5 layout `hazsim-dataset` (see docs/data-formats.md).
//! Every C++ reader of the data goes through this module.

#include "hazsim/core/enum_text.hpp"
#include "hazsim/core/danger.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace hazsim {

enum class Split : std::uint8_t { train = 0, val = 1, test = 2 };
inline constexpr int kSplitCount = 3;
inline const EnumText<Split> kSplitWords{{Split::train, "train"}, {Split::val, "val"}, {Split::test, "test"}};
inline std::string_view split_name(Split split) { return kSplitWords.name(split); }
inline std::optional<Split> parse_split(std::string_view name) { return kSplitWords.parse(name); }

//! One annotated image. Its index in Dataset::images() is its identity everywhere in hazsim.
struct Image {
  std::string movie;
  std::string scene;    //!< scene name inside the movie, e.g. "Bridge_129"
  std::string key;      //!< the image's key in the original pickle, e.g. "15"
  std::string img_path; //!< path inside the image archive, e.g. "train/EscapeFromNewYork/…/img15.png"
  Split split = Split::train;
  DangerVotes votes{};  //!< 15 votes (14 for 11 images)
  int mode = 0;         //!< ground-truth danger D̃ as stored by the dataset's authors
  double entropy = 0;   //!< entropy of the vote PMF, as stored
  double median = 0;    //!< median of the vote PMF, as stored
  std::uint32_t scene_index = 0; //!< index into Dataset::scenes()
};

//! A scene (clip): the unit that never straddles two splits.
struct Scene {
  std::string movie;
  std::string name;
  Split split = Split::train;
  //! "movie/name", unique across the dataset.
  std::string id() const { return movie + "/" + name; }
};

//! One annotator's keyword for an image, with that annotator's danger rating η.
struct KeywordTuple {
  std::uint32_t image = 0;
  std::string text; //!< as typed (not normalised)
  int rating = 0;
};

class Dataset {
public:
  //! HDF5 layout identifiers.
  static constexpr std::string_view kFiletype = "hazsim-dataset";
  static constexpr std::int64_t kVersion = 1;

  //! Builds a dataset from records, deriving the scenes and checking every invariant (votes,
  //! levels, one split per scene, keyword image indices). `origin` names the input in messages.
  static Dataset from_records(std::vector<Image> images, std::vector<KeywordTuple> keywords,
                              std::string source_sha256, std::string_view origin);
  //! Reads and validates a `hazsim-dataset` file.
  static Dataset load(const std::filesystem::path& path);
  //! Writes the dataset atomically.
  void save(const std::filesystem::path& path) const;

  const std::vector<Image>& images() const { return images_; }
  const std::vector<Scene>& scenes() const { return scenes_; }
  const std::vector<KeywordTuple>& keywords() const { return keywords_; }
  //! The keyword tuples of one image (keywords are stored grouped by image).
  std::span<const KeywordTuple> keywords_of(std::size_t image) const;
  //! SHA-256 of the pickle this dataset was imported from.
  const std::string& source_sha256() const { return source_sha256_; }
  //! Index of the image with this img_path, if any.
  std::optional<std::size_t> find_image(std::string_view img_path) const;

private:
  std::vector<Image> images_;
  std::vector<Scene> scenes_;
  std::vector<KeywordTuple> keywords_;
  std::vector<std::size_t> keyword_begin_; // per image, plus one past the end
  std::string source_sha256_;
  std::unordered_map<std::string, std::size_t> image_by_path_;
};

//! The images of `split`, in dataset order.
std::vector<std::size_t> images_of_split(const Dataset& dataset, Split split);

} // namespace hazsim
