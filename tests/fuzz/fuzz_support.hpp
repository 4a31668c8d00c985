#pragma once
// Shared pieces of the fuzz targets. A reader under fuzzing may accept its input or refuse it
// with an InputError (hazsim's one-line message); anything else escaping — another exception, a
// crash, a sanitizer report — is a finding.

#include "hazsim/core/error.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>

namespace hazsim::fuzz {

//! The input as text.
inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

//! A per-process scratch file in /dev/shm (or the temp dir), rewritten for each input.
std::filesystem::path scratch_file(std::string_view suffix);

//! Writes bytes to `path`, replacing it.
void write_bytes(const std::filesystem::path& path, std::string_view bytes);

//! Runs `read`; InputError and UsageError are accepted outcomes, anything else propagates.
template <class Read> void expect_clean(Read&& read) {
  try {
    read();
  } catch (const InputError&) {
  } catch (const UsageError&) {
  }
}

} // namespace hazsim::fuzz
