#include "hazsim/data/embedding_import.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/core/hash.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <fstream>
#include <unordered_map>

namespace hazsim {
namespace fs = std::filesystem;

namespace {

// A word listed twice would make lookups depend on which copy the index kept.
class DuplicateCheck {
public:
  //! The 1-based position where `word` was seen before, or 0 for a new word.
  std::size_t seen_at(const std::string& word, std::size_t position) {
    const auto [it, added] = first_.emplace(word, position);
    return added ? 0 : it->second;
  }

private:
  std::unordered_map<std::string, std::size_t> first_;
};

// Collects "vectors": {word: [v1 … vd, l2norm, index]} and "dimensions" from the wink JSON; all
// other members ("words", "unkVector", …) are skipped.
class WinkHandler : public nlohmann::json_sax<nlohmann::json> {
public:
  WinkHandler(std::string file, int expected) : file_(std::move(file)), expected_(expected) {
    table_.dimensions = expected;
  }

  bool null() override { return scalar(); }
  bool boolean(bool) override { return scalar(); }
  bool number_integer(number_integer_t value) override { return number(static_cast<double>(value)); }
  bool number_unsigned(number_unsigned_t value) override { return number(static_cast<double>(value)); }
  bool number_float(number_float_t value, const string_t&) override { return number(value); }
  bool string(string_t&) override { return in_vector() ? fail("vectors['" + word_ + "']", "a value is not a number") : scalar(); }
  bool binary(binary_t&) override { return scalar(); }

  bool start_object(std::size_t) override {
    ++depth_;
    return true;
  }
  bool key(string_t& key) override {
    if (depth_ == 1) {
      top_key_ = key;
    } else if (depth_ == 2 && top_key_ == "vectors") {
      word_ = key;
    }
    return true;
  }
  bool end_object() override {
    --depth_;
    return true;
  }
  bool start_array(std::size_t) override {
    ++depth_;
    if (in_vector()) {
      row_.clear();
    }
    return true;
  }
  bool end_array() override {
    if (in_vector()) {
      // The package appends the vector's L2 norm and the word's index to its d values.
      if (row_.size() < static_cast<std::size_t>(expected_)) {
        return fail("vectors['" + word_ + "']", std::to_string(row_.size()) + " values, expected " +
                                                     std::to_string(expected_));
      }
      if (const std::size_t previous = duplicates_.seen_at(word_, table_.words.size() + 1)) {
        return fail("vectors['" + word_ + "']", "the word appears twice (entries " + std::to_string(previous) +
                                                     " and " + std::to_string(table_.words.size() + 1) + ")");
      }
      table_.words.push_back(word_);
      table_.values.insert(table_.values.end(), row_.begin(), row_.begin() + expected_);
    }
    --depth_;
    return true;
  }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception&) override {
    return fail("byte " + std::to_string(position), "invalid or truncated JSON");
  }

  EmbeddingTable take() {
    if (!error_.empty()) {
      throw InputError(file_, error_place_, error_);
    }
    if (table_.words.empty()) {
      throw InputError(file_, "", "no \"vectors\" object with word vectors");
    }
    return std::move(table_);
  }

private:
  bool in_vector() const { return depth_ == 3 && top_key_ == "vectors"; }

  bool scalar() { return true; }

  bool number(double value) {
    if (depth_ == 1 && top_key_ == "dimensions" && value != expected_) {
      // {:g}, not an integer cast: the value may be any double (a cast of 3e25 is undefined).
      return fail("dimensions", fmt::format("the file holds {:g}-d vectors, expected {}", value, expected_));
    }
    if (in_vector()) {
      if (!std::isfinite(value)) {
        return fail("vectors['" + word_ + "']", "non-finite value");
      }
      row_.push_back(static_cast<float>(value));
    }
    return true;
  }

  bool fail(std::string place, std::string problem) {
    if (error_.empty()) {
      error_place_ = std::move(place);
      error_ = std::move(problem);
    }
    return false;
  }

  std::string file_;
  int expected_;
  int depth_ = 0;
  std::string top_key_;
  std::string word_;
  std::vector<float> row_;
  EmbeddingTable table_;
  DuplicateCheck duplicates_;
  std::string error_place_;
  std::string error_;
};

} // namespace

EmbeddingTable parse_wink_json(std::string_view text, std::string_view origin, int expected_dimensions) {
  WinkHandler handler(std::string(origin), expected_dimensions);
  nlohmann::json::sax_parse(text, &handler);
  return handler.take();
}

EmbeddingTable read_wink_json(const fs::path& path, int expected_dimensions) {
  return parse_wink_json(read_file(path), path.string(), expected_dimensions);
}

EmbeddingTable read_glove_text(const fs::path& path, int expected_dimensions) {
  std::ifstream in(path);
  if (!in) {
    throw InputError(path.string(), "", "cannot open");
  }
  return read_glove_text(in, path.string(), expected_dimensions);
}

EmbeddingTable read_glove_text(std::istream& in, std::string_view origin, int expected_dimensions) {
  const std::string file(origin);
  EmbeddingTable table;
  table.dimensions = expected_dimensions;
  DuplicateCheck duplicates;
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) {
      continue;
    }
    const std::string place = "line " + std::to_string(line_number);
    const auto word_end = line.find(' ');
    if (word_end == std::string::npos || word_end == 0) {
      throw InputError(file, place, "expected a word followed by numbers");
    }
    const char* cursor = line.data() + word_end;
    const char* const end = line.data() + line.size();
    int count = 0;
    while (cursor < end) {
      while (cursor < end && *cursor == ' ') ++cursor;
      if (cursor == end) break;
      float value = 0;
      const auto [next, status] = std::from_chars(cursor, end, value);
      if (status != std::errc() || !std::isfinite(value)) {
        throw InputError(file, place, "value " + std::to_string(count + 1) + " is not a finite number");
      }
      table.values.push_back(value);
      ++count;
      cursor = next;
    }
    if (count != expected_dimensions) {
      throw InputError(file, place,
                       std::to_string(count) + " values, expected " + std::to_string(expected_dimensions) +
                           " (a GloVe file of another dimension?)");
    }
    std::string word = line.substr(0, word_end);
    if (const std::size_t previous = duplicates.seen_at(word, line_number)) {
      throw InputError(file, place, "the word '" + word + "' already appeared on line " + std::to_string(previous));
    }
    table.words.push_back(std::move(word));
  }
  if (table.words.empty()) {
    throw InputError(file, "", "no word vectors (empty file?)");
  }
  return table;
}

namespace {
bool looks_like_json(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  char c = 0;
  while (in.get(c)) {
    if (c != ' ' && c != '\n' && c != '\r' && c != '\t') {
      return c == '{';
    }
  }
  return false;
}
} // namespace

ConversionOutcome convert_embeddings(const fs::path& source, const fs::path& store, int expected_dimensions,
                                     bool force) {
  std::error_code error;
  if (!fs::is_regular_file(source, error)) {
    throw InputError(source.string(), "", "no such file");
  }
  const std::string sha256 = sha256_file(source);
  const auto recorded = EmbeddingStore::recorded_source(store);
  if (!force && recorded && recorded->sha256 == sha256) {
    return ConversionOutcome::up_to_date;
  }
  const bool json = looks_like_json(source);
  const EmbeddingTable table =
      json ? read_wink_json(source, expected_dimensions) : read_glove_text(source, expected_dimensions);
  EmbeddingStore::save(store, table,
                       EmbeddingSource{fs::absolute(source).string(), json ? "wink-json" : "glove-text", sha256});
  return ConversionOutcome::converted;
}

} // namespace hazsim
