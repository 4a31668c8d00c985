#pragma once
//! \file subprocess.hpp
//! Running a helper program (the Python dataset importer) and collecting what it printed.

#include <string>
#include <vector>

namespace hazsim {

struct ProcessResult {
  int exit_status = -1; //!< the exit status, or 128 + signal number when killed by a signal
  std::string standard_output;
  std::string standard_error;
};

//! Runs argv[0] (looked up on PATH) with the arguments, without a shell, and waits for it.
//! Throws UsageError when the program cannot be started at all.
ProcessResult run_process(const std::vector<std::string>& argv);

} // namespace hazsim
