#pragma once
//! \file hash.hpp
//! SHA-256 (OpenSSL) of files and bytes, as lower-case hex — the same text `sha256sum` prints.
//! Caches record the hashes of their inputs, so a stale cache is detected and rebuilt.

#include <filesystem>
#include <string>
#include <string_view>

namespace hazsim {

//! Hash of a file's bytes; InputError if it cannot be read.
std::string sha256_file(const std::filesystem::path& path);
//! Hash of a byte string.
std::string sha256_bytes(std::string_view bytes);

} // namespace hazsim
