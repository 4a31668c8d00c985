#pragma once
// Shared helpers for the GoogleTest suite: temporary directories, running the CLI, and the real
// data prepared by the set-up (tests that need it fail with a clear message when it is missing).

#include "hazsim/data/dataset.hpp"
#include "hazsim/data/embeddings.hpp"
#include "hazsim/core/subprocess.hpp"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace hazsim::testing {

//! A fresh directory, removed with its content at the end of the test.
class TempDir {
public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
  std::filesystem::path path_;
};

//! Writes `content` to `path` (creating directories).
void write_text(const std::filesystem::path& path, const std::string& content);

//! Runs the built `hazsim` with `arguments`; `environment` entries ("NAME=value") are added.
ProcessResult run_hazsim(const std::vector<std::string>& arguments,
                         const std::vector<std::string>& environment = {});

//! The number of lines in `text` (a final line without newline counts).
int line_count(const std::string& text);

//! What every bad input must give: exit status 2, one line on stderr starting "hazsim: error: "
//! and containing `expected`, nothing on stdout (no partial output).
void expect_one_line_error(const ProcessResult& result, const std::string& expected);

//! The real dataset and GloVe store, as prepared by `make setup` (loaded once per process).
const Dataset& real_dataset();
const EmbeddingStore& real_embeddings();
std::filesystem::path real_dataset_file();
std::filesystem::path real_embedding_file();

//! The message of the InputError that `action` throws; a test failure (and "") when it throws none.
std::string input_error_message(const std::function<void()>& action);

//! A copy of the first `bytes` bytes of a file: a truncated input.
void truncate_copy(const std::filesystem::path& from, const std::filesystem::path& to, std::size_t bytes);

} // namespace hazsim::testing
