#include "hazsim/data/dataset_import.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/hash.hpp"
#include "hazsim/core/python_tool.hpp"

#include <nlohmann/json.hpp>

#include <limits>

namespace hazsim {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::string_view kJsonFormat = "hazsim-dataset-json";
constexpr int kJsonVersion = 1;

const json& member(const json& object, const char* name, std::string_view origin, const std::string& place) {
  auto it = object.find(name);
  if (it == object.end()) {
    throw InputError(origin, place, std::string("missing field '") + name + "'");
  }
  return *it;
}

// Reads one field, turning nlohmann's type errors into a message with the image's place.
template <class T> T field(const json& object, const char* name, std::string_view origin, const std::string& place) {
  try {
    return member(object, name, origin, place).get<T>();
  } catch (const json::exception&) {
    throw InputError(origin, place, std::string("field '") + name + "' has the wrong type");
  }
}

// An integer in int range. nlohmann's get<int>() would also accept a float (undefined behaviour
// beyond int range) or wrap a large integer.
int checked_int(const json& value, std::string_view origin, const std::string& place, const std::string& what) {
  if (!value.is_number_integer() || value.get<long long>() < std::numeric_limits<int>::min() ||
      value.get<long long>() > std::numeric_limits<int>::max() ||
      (value.is_number_unsigned() && value.get<unsigned long long>() > std::numeric_limits<int>::max())) {
    throw InputError(origin, place, what + " must be an integer");
  }
  return value.get<int>();
}

int int_field(const json& object, const char* name, std::string_view origin, const std::string& place) {
  return checked_int(member(object, name, origin, place), origin, place, std::string("field '") + name + "'");
}

Image image_from_json(const json& entry, std::size_t index, std::string_view origin) {
  const std::string place = "images[" + std::to_string(index) + "]";
  if (!entry.is_object()) {
    throw InputError(origin, place, "expected an object");
  }
  Image image;
  image.movie = field<std::string>(entry, "movie", origin, place);
  image.scene = field<std::string>(entry, "scene", origin, place);
  image.key = field<std::string>(entry, "key", origin, place);
  image.img_path = field<std::string>(entry, "img_path", origin, place);
  const auto split = parse_split(field<std::string>(entry, "split", origin, place));
  if (!split) {
    throw InputError(origin, place, "unknown split");
  }
  image.split = *split;
  const json& votes = member(entry, "votes", origin, place);
  if (!votes.is_array() || votes.size() != kDangerLevels) {
    throw InputError(origin, place, "votes must hold 5 counts");
  }
  for (std::size_t level = 0; level < kDangerLevels; ++level) {
    image.votes[level] = checked_int(votes[level], origin, place, "each vote count");
  }
  image.mode = int_field(entry, "mode", origin, place);
  image.entropy = field<double>(entry, "entropy", origin, place);
  image.median = field<double>(entry, "median", origin, place);
  return image;
}

} // namespace

Dataset dataset_from_import_json(std::string_view json_text, std::string_view origin) {
  json document;
  try {
    document = json::parse(json_text);
  } catch (const json::parse_error& error) {
    throw InputError(origin, "byte " + std::to_string(error.byte), "invalid JSON from the importer");
  } catch (const json::exception& error) { // e.g. out_of_range: a number too large for a double
    throw InputError(origin, "", std::string("invalid JSON from the importer: ") + error.what());
  }
  auto format = document.is_object() ? document.find("format") : document.end();
  auto version = document.is_object() ? document.find("version") : document.end();
  if (format == document.end() || version == document.end() || *format != kJsonFormat || *version != kJsonVersion) {
    throw InputError(origin, "", "not hazsim-dataset-json version 1");
  }
  const auto images_json = document.find("images");
  if (images_json == document.end() || !images_json->is_array()) {
    throw InputError(origin, "", "missing 'images' array");
  }
  std::vector<Image> images;
  std::vector<KeywordTuple> keywords;
  for (std::size_t i = 0; i < images_json->size(); ++i) {
    const json& entry = (*images_json)[i];
    images.push_back(image_from_json(entry, i, origin));
    const std::string place = "images[" + std::to_string(i) + "].language";
    const json& language = member(entry, "language", origin, place);
    if (!language.is_array()) {
      throw InputError(origin, place, "expected an array of [keyword, rating] pairs");
    }
    for (const json& pair : language) {
      if (!pair.is_array() || pair.size() != 2 || !pair[0].is_string()) {
        throw InputError(origin, place, "expected [keyword, rating] pairs");
      }
      keywords.push_back(KeywordTuple{static_cast<std::uint32_t>(i), pair[0].get<std::string>(),
                                      checked_int(pair[1], origin, place, "a rating")});
    }
  }
  return Dataset::from_records(std::move(images), std::move(keywords),
                               field<std::string>(document, "source_sha256", origin, ""), origin);
}

namespace {
bool is_current_import(const fs::path& output, const std::string& source_sha256) {
  std::error_code error;
  if (!fs::exists(output, error)) {
    return false;
  }
  try {
    return Dataset::load(output).source_sha256() == source_sha256;
  } catch (const InputError&) {
    return false; // an unreadable or older output is simply rebuilt
  }
}

} // namespace

ImportOutcome import_dataset(const fs::path& pickle, const fs::path& output, bool force) {
  const std::string source_sha256 = sha256_file(pickle);
  if (!force && is_current_import(output, source_sha256)) {
    return ImportOutcome::up_to_date;
  }
  const std::string converted = run_python_tool("tools/import_dataset.py", {pickle.string()}, pickle.string());
  const Dataset dataset = dataset_from_import_json(converted, pickle.string());
  if (dataset.source_sha256() != source_sha256) {
    throw InputError(pickle.string(), "", "changed while it was being imported");
  }
  dataset.save(output);
  return ImportOutcome::imported;
}

} // namespace hazsim
