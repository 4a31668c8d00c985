#pragma once
// "; did you mean …?" for a command line CLI11 refused: the first word it did not expect, against
// the subcommands and options of the (sub)command the line reached. CLI11 names the word but
// suggests nothing.

#include <CLI/CLI.hpp>

#include <string>

namespace hazsim::cli {

//! The hint for the command line `app` has just refused ("" when no word is near a known name).
std::string typo_hint(const CLI::App& app);

} // namespace hazsim::cli
