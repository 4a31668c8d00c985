#pragma once
//! \file embeddings.hpp
//! Word vectors (GloVe) in hazsim's compact store: one float32 matrix, the vocabulary and a
//! format version in an HDF5 file of filetype `hazsim-embeddings` (docs/data-formats.md).
//! Loading the 341K × 100 GloVe store takes a fraction of a second.

#include "hazsim/core/large_buffer.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace hazsim {

//! Words and their vectors as read from some source, before they become a store.
struct EmbeddingTable {
  int dimensions = 0;
  std::vector<std::string> words;
  std::vector<float> values; //!< words.size() × dimensions, row-major
};

//! Where a store's vectors came from.
struct EmbeddingSource {
  std::string path;
  std::string format; //!< "wink-json" or "glove-text"
  std::string sha256; //!< of the source file's bytes
};

class EmbeddingStore {
public:
  static constexpr std::string_view kFiletype = "hazsim-embeddings";
  static constexpr std::int64_t kVersion = 1;

  EmbeddingStore() = default;
  EmbeddingStore(EmbeddingStore&&) = default;
  EmbeddingStore& operator=(EmbeddingStore&&) = default;
  EmbeddingStore(const EmbeddingStore&) = delete; // the index holds views into this object
  EmbeddingStore& operator=(const EmbeddingStore&) = delete;

  //! Reads and checks a store file.
  static EmbeddingStore load(const std::filesystem::path& path);
  //! The recorded source of a store file of this version; nothing if it is missing, unreadable or
  //! of another version (used to decide whether a conversion is up to date).
  static std::optional<EmbeddingSource> recorded_source(const std::filesystem::path& path);
  //! Writes a table as a store file, atomically.
  static void save(const std::filesystem::path& path, const EmbeddingTable& table, const EmbeddingSource& source);

  std::size_t size() const { return count_; }
  int dimensions() const { return dimensions_; }
  //! The vector of an exact (already normalised) word, or nothing for an unknown word.
  std::optional<std::span<const float>> find(std::string_view word) const;
  std::span<const float> vector(std::size_t index) const;
  std::string_view word(std::size_t index) const;
  const EmbeddingSource& source() const { return source_; }

private:
  int dimensions_ = 0;
  std::size_t count_ = 0;
  std::vector<char> vocabulary_;          // all words, concatenated (a vector, unlike a string,
                                          // keeps its bytes in place when moved)
  std::vector<std::uint64_t> offsets_;    // word i is vocabulary_[offsets_[i], offsets_[i+1])
  LargeBuffer<float> values_;
  std::unordered_map<std::string_view, std::uint32_t> index_; // views into vocabulary_
  EmbeddingSource source_;
};

} // namespace hazsim
