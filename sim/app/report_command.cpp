// `hazsim report DIR`: one self-contained report.html for a sweep, a study or a leaderboard. The
// page is made by analysis/report.py (in hazsim's home: the checkout, or share/hazsim of an
// install) with the analysis scripts' own figures; this command runs it with Debian's Python
// ($HAZSIM_PYTHON overrides) and this very hazsim to replay the mission it shows.

#include "commands.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/core/python_tool.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace hazsim::cli {
namespace {

struct ReportOptions {
  std::string directory;
  std::string out;
  std::vector<std::string> python, plugins;
};

[[noreturn]] void run_report(const ReportOptions& options) {
  const std::filesystem::path directory = options.directory;
  std::error_code missing;
  if (!std::filesystem::is_directory(directory, missing)) {
    throw InputError(options.directory, "", "no such directory (a sweep's, a study's or a leaderboard's output)");
  }
  if (!std::filesystem::exists(directory / "results.h5", missing) &&
      !std::filesystem::exists(directory / "study.csv", missing) &&
      !std::filesystem::exists(directory / "leaderboard.csv", missing)) {
    throw InputError(options.directory, "",
                     "neither a sweep (results.h5), a study (study.csv) nor a leaderboard (leaderboard.csv)");
  }
  const std::filesystem::path script = paths::home_directory() / "analysis" / "report.py";
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  std::vector<std::string> arguments{python_interpreter(), script.string(), options.directory, "--hazsim",
                                     error ? std::string("hazsim") : self.string()};
  if (!options.out.empty()) {
    arguments.insert(arguments.end(), {"--out", options.out});
  }
  for (const std::string& file : options.python) {
    arguments.insert(arguments.end(), {"--python", file});
  }
  for (const std::string& file : options.plugins) {
    arguments.insert(arguments.end(), {"--plugin", file});
  }
  std::vector<char*> argv;
  for (std::string& argument : arguments) {
    argv.push_back(argument.data());
  }
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  execv(argv[0], argv.data()); // the script's output and exit status are the command's
  throw UsageError(fmt::format("report: cannot run {} ({}); set HAZSIM_PYTHON to a Python 3 with h5py, matplotlib "
                               "and markdown",
                               argv[0], std::strerror(errno)));
}

} // namespace

void add_report_command(CLI::App& app) {
  auto options = std::make_shared<ReportOptions>();
  auto* command = app.add_subcommand("report", "Write one self-contained report.html for a sweep, a study or a "
                                               "leaderboard: its tables, figures, the paper's claims, one animated "
                                               "mission and the provenance (analysis/report.py)");
  command->add_option("directory", options->directory, "a sweep's, a study's or a leaderboard's directory")->required();
  command->add_option("--out", options->out, "the page to write (default: DIRECTORY/report.html)");
  command->add_option("--python", options->python, "Python planners the shown mission needs (repeatable)");
  command->add_option("--plugin", options->plugins, "plug-ins the shown mission needs (repeatable)");
  command->callback([options] { run_report(*options); });
}

} // namespace hazsim::cli
