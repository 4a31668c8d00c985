#include "hazsim/core/python_tool.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/core/subprocess.hpp"

#include <cstdlib>

namespace hazsim {
namespace {

std::string last_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) {
    text.pop_back();
  }
  const auto newline = text.find_last_of('\n');
  return newline == std::string::npos ? text : text.substr(newline + 1);
}

} // namespace

std::string python_interpreter() {
  const char* chosen = std::getenv("HAZSIM_PYTHON");
  return chosen && *chosen ? chosen : "/usr/bin/python3";
}

std::string run_python_tool(const std::filesystem::path& script, const std::vector<std::string>& arguments,
                            const std::string& input) {
  std::vector<std::string> argv{python_interpreter(), (paths::home_directory() / script).string()};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  ProcessResult result = run_process(argv);
  if (result.exit_status != 0) {
    // The tool already says "FILE: problem" in one line; pass it on unchanged.
    const std::string message = last_line(result.standard_error);
    throw InputError(message.empty() ? input + ": " + script.filename().string() + " failed with status " +
                                           std::to_string(result.exit_status)
                                     : message);
  }
  return std::move(result.standard_output);
}

} // namespace hazsim
