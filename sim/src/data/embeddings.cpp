#include "hazsim/data/embeddings.hpp"

#include "hazsim/io/atomic_file.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/io/h5.hpp"

#include <cmath>
#include <limits>

namespace hazsim {
namespace fs = std::filesystem;

void EmbeddingStore::save(const fs::path& path, const EmbeddingTable& table, const EmbeddingSource& source) {
  const std::size_t n = table.words.size();
  const auto d = static_cast<std::size_t>(table.dimensions);
  if (table.values.size() != n * d) {
    throw InputError(source.path, "", "internal error: vector table of the wrong size");
  }
  std::vector<std::uint8_t> vocabulary;
  std::vector<std::uint64_t> offsets{0};
  offsets.reserve(n + 1);
  for (const std::string& word : table.words) {
    vocabulary.insert(vocabulary.end(), word.begin(), word.end());
    offsets.push_back(vocabulary.size());
  }
  AtomicFile output(path);
  {
    const h5::Node file = h5::Node::create_file(output.temporary_path());
    h5::stamp_layout(file, kFiletype, kVersion);
    file.set_attribute("dimensions", static_cast<std::int64_t>(d));
    file.set_attribute("words", static_cast<std::int64_t>(n));
    file.set_attribute("source_path", source.path);
    file.set_attribute("source_format", source.format);
    file.set_attribute("source_sha256", source.sha256);
    file.write("vectors", table.values, {n, d});
    file.write("vocabulary", vocabulary);
    file.write("vocabulary_offsets", offsets);
  }
  output.commit();
}

namespace {
EmbeddingSource source_of(const h5::Node& file) {
  return EmbeddingSource{file.string_attribute("source_path"), file.string_attribute("source_format"),
                         file.string_attribute("source_sha256")};
}
} // namespace

std::optional<EmbeddingSource> EmbeddingStore::recorded_source(const fs::path& path) {
  std::error_code error;
  if (!fs::exists(path, error)) {
    return std::nullopt;
  }
  try {
    const h5::Node file = h5::open_layout(path, kFiletype, kVersion);
    return source_of(file);
  } catch (const InputError&) {
    return std::nullopt;
  }
}

EmbeddingStore EmbeddingStore::load(const fs::path& path) {
  const h5::Node file = h5::open_layout(path, kFiletype, kVersion);
  EmbeddingStore store;
  const std::int64_t dimensions = file.int_attribute("dimensions");
  const std::int64_t words = file.int_attribute("words");
  // Words are indexed by 32 bits; and the vectors' shape is checked before their memory is taken,
  // so that no attribute alone can ask for more memory than the file's own dataset holds.
  if (dimensions <= 0 || dimensions > 100000 || words < 0 || words > std::numeric_limits<std::uint32_t>::max()) {
    file.fail("", "implausible 'dimensions' or 'words' attribute");
  }
  const std::vector<hsize_t> shape{static_cast<hsize_t>(words), static_cast<hsize_t>(dimensions)};
  if (file.shape("vectors") != shape) {
    file.fail("vectors", "its shape is not [words, dimensions]");
  }
  store.dimensions_ = static_cast<int>(dimensions);
  store.count_ = static_cast<std::size_t>(words);
  store.values_ = LargeBuffer<float>(static_cast<std::size_t>(words) * static_cast<std::size_t>(dimensions));
  file.read_into<float>("vectors", store.values_.span(), shape);
  store.offsets_ = file.read_shaped<std::uint64_t>("vocabulary_offsets", {static_cast<hsize_t>(words) + 1});
  const std::vector<std::uint8_t> bytes = file.read<std::uint8_t>("vocabulary");
  store.vocabulary_.assign(bytes.begin(), bytes.end());
  if (store.offsets_.front() != 0 || store.offsets_.back() != store.vocabulary_.size()) {
    file.fail("vocabulary_offsets", "do not span the vocabulary");
  }
  store.index_.reserve(store.count_);
  for (std::size_t i = 0; i < store.count_; ++i) {
    if (store.offsets_[i + 1] < store.offsets_[i]) {
      file.fail("vocabulary_offsets", "not increasing at word " + std::to_string(i));
    }
    store.index_.emplace(store.word(i), static_cast<std::uint32_t>(i));
  }
  store.source_ = source_of(file);
  return store;
}

std::string_view EmbeddingStore::word(std::size_t index) const {
  return std::string_view(vocabulary_.data() + offsets_[index], offsets_[index + 1] - offsets_[index]);
}

std::span<const float> EmbeddingStore::vector(std::size_t index) const {
  return values_.span().subspan(index * static_cast<std::size_t>(dimensions_),
                                                 static_cast<std::size_t>(dimensions_));
}

std::optional<std::span<const float>> EmbeddingStore::find(std::string_view word) const {
  auto it = index_.find(word);
  if (it == index_.end()) {
    return std::nullopt;
  }
  return vector(it->second);
}

} // namespace hazsim
