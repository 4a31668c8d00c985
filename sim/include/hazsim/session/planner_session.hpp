#pragma once
//! \file planner_session.hpp
//! The planners a front end (the command line, the Python module) offers: the built-ins, the
//! plug-in libraries and the Python files it was asked to load. The libraries must outlive every
//! registry entry and planner made from their code; one place keeps that order of destruction.

#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/planners/plugin.hpp"

#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace hazsim {

//! Where a command's planners beyond the built-ins come from: `--plugin LIB` and `--python FILE.py`.
struct PlannerSources {
  std::vector<std::string> plugins;
  std::vector<std::string> python;
};

class PlannerSession {
public:
  //! The built-ins, then each plug-in, then each Python file in turn (InputError or UsageError
  //! naming a file that cannot be loaded).
  explicit PlannerSession(const PlannerSources& sources = {});
  PlannerSession(const PlannerSession&) = delete;
  PlannerSession& operator=(const PlannerSession&) = delete;

  PlannerRegistry& registry() { return registry_; }
  const PlannerRegistry& registry() const { return registry_; }
  //! Loads one more plug-in into the registry.
  void load_plugin(const std::string& file);
  //! Runs one more Python file of planners (session/python_planners.hpp) into the registry; a file
  //! already run (named by `--python` and by the scenario, say) is not run again.
  void load_python(const std::string& file);

private:
  std::set<std::filesystem::path> python_files_;
  std::vector<std::unique_ptr<PluginLibrary>> plugins_; // first: destroyed after the registry
  PlannerRegistry registry_ = PlannerRegistry::with_builtins();
};

} // namespace hazsim
