#include "test_support.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/paths.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <random>

namespace hazsim::testing {
namespace fs = std::filesystem;

std::string input_error_message(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

TempDir::TempDir() {
  std::random_device entropy;
  path_ = fs::temp_directory_path() / ("hazsim-test-" + std::to_string(entropy()) + std::to_string(entropy()));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

void write_text(const fs::path& path, const std::string& content) {
  if (!path.parent_path().empty()) {
    fs::create_directories(path.parent_path());
  }
  std::ofstream out(path, std::ios::binary);
  out << content;
}

ProcessResult run_hazsim(const std::vector<std::string>& arguments, const std::vector<std::string>& environment) {
  std::vector<std::string> command{"env"};
  command.insert(command.end(), environment.begin(), environment.end());
  command.emplace_back(HAZSIM_CLI);
  command.insert(command.end(), arguments.begin(), arguments.end());
  return run_process(command);
}

int line_count(const std::string& text) {
  if (text.empty()) {
    return 0;
  }
  int lines = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  return text.back() == '\n' ? lines : lines + 1;
}

void expect_one_line_error(const ProcessResult& result, const std::string& expected) {
  EXPECT_EQ(result.exit_status, 2) << result.standard_error;
  EXPECT_EQ(line_count(result.standard_error), 1) << result.standard_error;
  EXPECT_THAT(result.standard_error, ::testing::StartsWith("hazsim: error: "));
  EXPECT_THAT(result.standard_error, ::testing::HasSubstr(expected));
  EXPECT_EQ(result.standard_output, "");
}

namespace {
fs::path require_file(const fs::path& path) {
  if (!fs::exists(path)) {
    ADD_FAILURE() << path << " is missing: run `make setup` first";
    throw std::runtime_error("missing real data");
  }
  return path;
}
} // namespace

fs::path real_dataset_file() { return require_file(paths::default_dataset_file()); }
fs::path real_embedding_file() { return require_file(paths::default_embedding_store()); }

const Dataset& real_dataset() {
  static const Dataset dataset = Dataset::load(real_dataset_file());
  return dataset;
}

const EmbeddingStore& real_embeddings() {
  static const EmbeddingStore store = EmbeddingStore::load(real_embedding_file());
  return store;
}

void truncate_copy(const fs::path& from, const fs::path& to, std::size_t bytes) {
  std::ifstream in(from, std::ios::binary);
  std::string content(bytes, '\0');
  in.read(content.data(), static_cast<std::streamsize>(bytes));
  content.resize(static_cast<std::size_t>(in.gcount()));
  write_text(to, content);
}

} // namespace hazsim::testing
