#pragma once
// The subcommands of `hazsim`. Each add_* function attaches one subcommand (and its own
// subcommands) to the application; the work itself is done by libhazsim.

#include <CLI/CLI.hpp>

namespace hazsim::cli {

void add_data_command(CLI::App& app);
void add_map_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_run_command(CLI::App& app);

} // namespace hazsim::cli
