#pragma once
//! \file text_file.hpp
//! Whole-file text input and atomic text output.

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace hazsim {

//! The whole content of a file; throws InputError naming the file if it cannot be read.
std::string read_file(const std::filesystem::path& path);

//! The file opened for binary reading (to stream it); throws InputError naming it if it cannot be opened.
std::ifstream open_input(const std::filesystem::path& path);

//! Writes `content` to `destination` atomically (see AtomicFile).
void write_file_atomically(const std::filesystem::path& destination, std::string_view content);

} // namespace hazsim
