#pragma once
// What the resumable-sweep tests share: the small scenario over many runs, `hazsim sweep` on it,
// the journal's block files, and the check that two sweeps' final results are the same, cell by
// cell, run by run (the planners' metric columns included) and byte for byte.

#include "hazsim/io/text_file.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/results/sweep_journal.hpp"

#include "sim_fixtures.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <fcntl.h>
#include <spawn.h>
#include <poll.h>
#include <sys/inotify.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>
#include <filesystem>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace hazsim::testing {

namespace fs = std::filesystem;

inline constexpr int kKilled = 128 + SIGKILL;

// 600 runs from four starts in blocks of 50: twelve blocks, well under a second.
inline std::string resume_scenario(const SmallInputs& inputs, std::uint64_t runs = 600, const std::string& extra = "") {
  std::string text = inputs.scenario_text("", extra);
  text = std::regex_replace(text, std::regex("runs = 40"), "runs = " + std::to_string(runs));
  text = std::regex_replace(text, std::regex("start = \"s\""), "start = [\"s\", \"a\", \"b\", \"d\"]");
  return text + SmallInputs::kPlanners;
}

inline std::vector<std::string> sweep_arguments(const SmallInputs& inputs, const fs::path& scenario, const fs::path& out,
                                                const std::vector<std::string>& extra = {}) {
  std::vector<std::string> arguments{"sweep",     scenario.string(),     "--out",          out.string(),
                                     "--dataset", inputs.files.dataset,  "--language-cache", inputs.files.language_cache,
                                     "--vision-cache", inputs.files.vision_cache, "--quiet"};
  if (std::find(extra.begin(), extra.end(), "--block-runs") == extra.end()) {
    arguments.insert(arguments.end(), {"--block-runs", "50"});
  }
  arguments.insert(arguments.end(), extra.begin(), extra.end());
  return arguments;
}

inline ProcessResult sweep(const SmallInputs& inputs, const fs::path& scenario, const fs::path& out,
                           const std::vector<std::string>& extra = {},
                           const std::vector<std::string>& environment = {}) {
  return run_hazsim(sweep_arguments(inputs, scenario, out, extra), environment);
}

inline std::vector<fs::path> block_files(const fs::path& out) {
  std::vector<fs::path> files;
  const fs::path journal = SweepJournal::directory_of(out);
  if (fs::exists(journal)) {
    for (const auto& entry : fs::directory_iterator(journal)) {
      const std::string name = entry.path().filename().string();
      // A block's shard (records "all") or the checkpoint after it ("none"); not a temporary.
      if ((name.starts_with("block-") || name.starts_with("totals-")) && name.ends_with(".h5")) {
        files.push_back(entry.path());
      }
    }
  }
  return files;
}

// The planners' metric columns of two results.h5 `runs` groups are the same, cell by cell.
inline void expect_same_metrics(const h5::Node& a, const h5::Node& b) {
  ASSERT_EQ(a.has("metrics"), b.has("metrics"));
  if (!a.has("metrics")) {
    return;
  }
  const std::size_t cells = a.shape("success").at(1);
  for (std::size_t c = 0; c < cells; ++c) {
    const std::string cell = std::to_string(c);
    ASSERT_EQ(a.group("metrics").has(cell), b.group("metrics").has(cell)) << "cell " << c;
    if (!a.group("metrics").has(cell)) {
      continue;
    }
    const std::string names = a.group("metrics").group(cell).string_attribute("names");
    ASSERT_EQ(names, b.group("metrics").group(cell).string_attribute("names"));
    std::stringstream list(names);
    for (std::string name; std::getline(list, name, ',');) {
      EXPECT_EQ(a.group("metrics").group(cell).read<double>(name), b.group("metrics").group(cell).read<double>(name))
          << "cell " << c << ", metric " << name; // exact
    }
  }
}

// The final results of two sweeps are the same: every cell, every run, every byte.
inline void expect_same_results(const fs::path& expected, const fs::path& actual) {
  ASSERT_TRUE(fs::exists(actual / "results.h5"));
  const h5::Node a = h5::Node::open_file(expected / "results.h5");
  const h5::Node b = h5::Node::open_file(actual / "results.h5");
  for (const char* name : {"runs", "successes", "hazard", "step_cap", "stranded", "both", "only_cell", "only_baseline"}) {
    EXPECT_EQ(a.group("cells").read<std::uint64_t>(name), b.group("cells").read<std::uint64_t>(name)) << name;
  }
  for (const char* name : {"rate", "ci_low", "ci_high", "mean_steps", "mean_time", "mean_path_length", "mcnemar_p"}) {
    EXPECT_EQ(a.group("cells").read<double>(name), b.group("cells").read<double>(name)) << name; // exact
  }
  EXPECT_EQ(a.has("runs"), b.has("runs"));
  if (a.has("runs") && b.has("runs")) {
    for (const char* name : {"start", "steps", "replans", "final_vertex"}) {
      EXPECT_EQ(a.group("runs").read<std::uint32_t>(name), b.group("runs").read<std::uint32_t>(name)) << name;
    }
    for (const char* name : {"success", "end"}) {
      EXPECT_EQ(a.group("runs").read<std::uint8_t>(name), b.group("runs").read<std::uint8_t>(name)) << name;
    }
    for (const char* name : {"time", "path_length"}) {
      EXPECT_EQ(a.group("runs").read<double>(name), b.group("runs").read<double>(name)) << name;
    }
    expect_same_metrics(a.group("runs"), b.group("runs"));
  }
  EXPECT_EQ(read_file(expected / "summary.csv"), read_file(actual / "summary.csv"));
  EXPECT_EQ(read_file(expected / "summary.md"), read_file(actual / "summary.md"));
  EXPECT_EQ(read_file(expected / "results.h5"), read_file(actual / "results.h5")); // byte for byte
  EXPECT_FALSE(fs::exists(SweepJournal::directory_of(actual))) << "the journal is removed at the end";
}

// A sweep started in the background: the tests signal or kill it from outside, once it has reached
// a state of their choice (wait_until_paused).
class BackgroundSweep {
public:
  //! `launcher` (a program and its arguments, e.g. mpirun's) comes before hazsim when given;
  //! `environment` ("NAME=value") is added to this process's.
  BackgroundSweep(const std::vector<std::string>& arguments, const fs::path& error_file,
                  const std::vector<std::string>& launcher = {}, const std::vector<std::string>& environment = {}) {
    std::vector<std::string> argv = launcher;
    argv.emplace_back(HAZSIM_CLI);
    argv.insert(argv.end(), arguments.begin(), arguments.end());
    std::vector<char*> pointers;
    for (std::string& word : argv) {
      pointers.push_back(word.data());
    }
    pointers.push_back(nullptr);
    std::vector<std::string> variables = environment;
    std::vector<char*> environment_pointers;
    for (char** variable = environ; *variable != nullptr; ++variable) {
      environment_pointers.push_back(*variable);
    }
    for (std::string& variable : variables) {
      environment_pointers.push_back(variable.data());
    }
    environment_pointers.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 2, error_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    const int status = posix_spawn(&pid_, argv[0].c_str(), &actions, nullptr, pointers.data(), environment_pointers.data());
    posix_spawn_file_actions_destroy(&actions);
    if (status != 0) {
      throw std::runtime_error("cannot start hazsim");
    }
  }
  ~BackgroundSweep() {
    if (!exit_status_) {
      ::kill(pid_, SIGKILL);
      wait();
    }
  }
  BackgroundSweep(const BackgroundSweep&) = delete;
  BackgroundSweep& operator=(const BackgroundSweep&) = delete;

  void signal(int number) const { ::kill(pid_, number); }
  pid_t pid() const { return pid_; }
  //! The exit status, or 128 + signal number.
  int wait() {
    if (!exit_status_) {
      int status = 0;
      ::waitpid(pid_, &status, 0);
      exit_status_ = decoded(status);
    }
    return *exit_status_;
  }
  //! False once it has ended (its exit status is then kept for wait()).
  bool running() {
    int status = 0;
    if (!exit_status_ && ::waitpid(pid_, &status, WNOHANG) == pid_) {
      exit_status_ = decoded(status);
    }
    return !exit_status_;
  }

private:
  static int decoded(int status) { return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WEXITSTATUS(status); }

  pid_t pid_ = -1;
  std::optional<int> exit_status_;
};

// The environment that pauses a sweep at a fault point (core/fault_injection.hpp) until it is
// signalled, announcing the pause in `paused_file`.
inline std::vector<std::string> pause_at(const std::string& point, const fs::path& paused_file) {
  return {"HAZSIM_TEST_PAUSE_AT=" + point, "HAZSIM_TEST_PAUSED_FILE=" + paused_file.string()};
}

// Waits until the sweep has announced its pause in `paused_file`; false when it ended first. The
// state is reached by the sweep's own hook, and the wait blocks on events — the file appearing in
// its directory (inotify) or the process ending (its pidfd) — never on a clock or a poll interval,
// so it holds on any machine, however fast or loaded.
inline bool wait_until_paused(BackgroundSweep& sweep, const fs::path& paused_file) {
  if (!sweep.running()) { // reaped already: no pidfd to open
    return fs::exists(paused_file);
  }
  const int watch = ::inotify_init1(IN_CLOEXEC);
  const int process = static_cast<int>(::syscall(SYS_pidfd_open, sweep.pid(), 0));
  if (watch < 0 || process < 0 ||
      ::inotify_add_watch(watch, paused_file.parent_path().c_str(), IN_CREATE | IN_CLOSE_WRITE | IN_MOVED_TO) < 0) {
    throw std::runtime_error("wait_until_paused: cannot watch the sweep");
  }
  bool paused = false;
  // Looked at after the watch is set, so that a file written in between is not missed.
  while (!(paused = fs::exists(paused_file)) && sweep.running()) {
    pollfd events[2] = {{watch, POLLIN, 0}, {process, POLLIN, 0}};
    ::poll(events, 2, -1);
    if (events[0].revents & POLLIN) {
      alignas(inotify_event) char buffer[4096];
      [[maybe_unused]] const ssize_t read_bytes = ::read(watch, buffer, sizeof buffer); // drained; the loop looks again
    }
  }
  ::close(watch);
  ::close(process);
  return paused;
}

} // namespace hazsim::testing
