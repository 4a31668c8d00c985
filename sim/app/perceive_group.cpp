// `hazsim perceive`: the group of perception subcommands (language, vision, fusion, …).

#include "commands.hpp"

namespace hazsim::cli {

CLI::App& perceive_group(CLI::App& app) {
  const auto existing = app.get_subcommands([](const CLI::App* sub) { return sub->get_name() == "perceive"; });
  if (!existing.empty()) {
    return *existing.front();
  }
  CLI::App* perceive = app.add_subcommand("perceive", "Perception: the language, vision and fusion caches and tables");
  perceive->require_subcommand(1);
  return *perceive;
}

} // namespace hazsim::cli
