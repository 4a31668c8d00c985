#include "continue_hint.hpp"

#include "hazsim/distributed/mpi_launch.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/text_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace hazsim::cli {

namespace {

std::string shell_quoted(const std::string& word) {
  const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string_view("_./=:@%+,-").find(c) != std::string_view::npos;
  });
  if (plain) {
    return word;
  }
  std::string quoted = "'";
  for (char c : word) {
    if (c == '\'') {
      quoted += "'\\''"; // close the quote, an escaped quote, reopen
    } else {
      quoted.push_back(c);
    }
  }
  return quoted + "'";
}

} // namespace

std::string this_command_line(std::initializer_list<std::string_view> drop, std::string_view append) {
  std::string command = "cd " + shell_quoted(std::filesystem::current_path().string()) + " &&";
  if (const std::optional<int> ranks = mpi_launch_size(); ranks && *ranks > 1) {
    command += fmt::format(" mpirun -np {}", *ranks); // any number of ranks may continue it (docs/mpi.md)
  }
  std::string arguments;
  try {
    arguments = read_file("/proc/self/cmdline");
  } catch (const InputError&) {
    return append.empty() ? std::string("the same command") : "the same command with " + std::string(append);
  }
  std::size_t begin = 0;
  while (begin < arguments.size()) {
    const std::size_t end = arguments.find('\0', begin);
    const std::string word = arguments.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    if (std::find(drop.begin(), drop.end(), word) == drop.end()) {
      command += ' ';
      command += shell_quoted(word); // (not " " + …: GCC 12 warns falsely of an overlapping copy there)
    }
    begin = end == std::string::npos ? arguments.size() : end + 1;
  }
  return append.empty() ? command : command + " " + std::string(append);
}

} // namespace hazsim::cli
