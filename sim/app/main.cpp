// hazsim: the command line. A thin layer over libhazsim; see `hazsim --help`.

#include "commands.hpp"
#include "mpi_ranks.hpp"
#include "typo_hint.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/version.hpp"

#include <fmt/format.h>

#include <cstdio>

int main(int argc, char** argv) {
  CLI::App app{"hazsim: risk-aware escape planning in hazardous buildings, with danger estimated\n"
               "from vision and language (IROS 2022) and a parallel Monte Carlo engine.",
               "hazsim"};
  app.set_version_flag("--version", hazsim::version_text());
  app.require_subcommand(1);
  // A command-line mistake is bad input like any other: one line, exit status 2.
  app.failure_message([](const CLI::App* failed, const CLI::Error& error) {
    return fmt::format("hazsim: error: {}{} (see --help)\n", error.what(), hazsim::cli::typo_hint(*failed));
  });
  hazsim::cli::add_data_command(app);
  hazsim::cli::add_perceive_language_commands(hazsim::cli::perceive_group(app));
  hazsim::cli::add_perceive_vision_command(hazsim::cli::perceive_group(app));
  hazsim::cli::add_perceive_fusion_command(hazsim::cli::perceive_group(app));
  hazsim::cli::add_perceive_tempering_command(hazsim::cli::perceive_group(app));
  hazsim::cli::add_perceive_reliability_command(hazsim::cli::perceive_group(app));
  hazsim::cli::add_map_command(app);
  hazsim::cli::add_sweep_command(app);
  hazsim::cli::add_run_command(app);
  hazsim::cli::add_hazard_command(app);
  hazsim::cli::add_solve_command(app);
  hazsim::cli::add_study_command(app);
  hazsim::cli::add_fit_command(app);
  hazsim::cli::add_claims_command(app);
  hazsim::cli::add_export_command(app);
  hazsim::cli::add_report_command(app);
  hazsim::cli::add_planners_command(app);
  hazsim::cli::add_bench_command(app);

  // Under an MPI launcher, every rank parses the same command line; rank 0 alone reports, for
  // the whole job (the other ranks' failures reach it as messages).
  const auto report = [] { return !hazsim::cli::quiet_rank(); };
  try {
    const hazsim::cli::MpiRanks ranks(argc, argv);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& error) {
      const int status = hazsim::cli::quiet_rank() ? (error.get_exit_code() == 0 ? 0 : 1) : app.exit(error);
      return status == 0 ? 0 : hazsim::kExitBadInput;
    }
  } catch (const hazsim::cli::CommandExit& exit) {
    return exit.status;
  } catch (const hazsim::InputError& error) {
    if (report()) {
      fmt::print(stderr, "hazsim: error: {}\n", error.what());
    }
    return hazsim::kExitBadInput;
  } catch (const hazsim::UsageError& error) {
    if (report()) {
      fmt::print(stderr, "hazsim: error: {}\n", error.what());
    }
    return hazsim::kExitBadInput;
  } catch (const std::exception& error) {
    if (report()) {
      fmt::print(stderr, "hazsim: internal error (please report): {}\n", error.what());
    }
    return 1;
  }
  return 0;
}
