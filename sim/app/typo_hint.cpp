#include "typo_hint.hpp"

#include "hazsim/core/nearest_name.hpp"

#include <vector>

namespace hazsim::cli {
namespace {

// The deepest subcommand the line selected: the unexpected words were meant for it.
const CLI::App& reached(const CLI::App& app) {
  const std::vector<CLI::App*> selected = app.get_subcommands();
  return selected.empty() ? app : reached(*selected.back());
}

} // namespace

std::string typo_hint(const CLI::App& app) {
  const CLI::App& command = reached(app);
  std::vector<std::string> names;
  for (const CLI::App* subcommand : command.get_subcommands([](const CLI::App*) { return true; })) {
    names.push_back(subcommand->get_name());
  }
  for (const CLI::Option* option : command.get_options()) {
    for (const std::string& name : option->get_lnames()) {
      names.push_back("--" + name);
    }
  }
  for (const std::string& word : command.remaining()) {
    if (const auto nearest = nearest_name(word, names)) {
      return "; did you mean '" + *nearest + "' (not '" + word + "')?";
    }
  }
  return "";
}

} // namespace hazsim::cli
