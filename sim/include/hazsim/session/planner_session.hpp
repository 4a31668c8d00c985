#pragma once
//! \file planner_session.hpp
//! The planners a front end (the command line, the Python module) offers: the built-ins and the
//! plug-in libraries it was asked to load, which must outlive every registry entry and planner made
//! from their code. One place keeps that order of destruction.

#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/planners/plugin.hpp"

#include <memory>
#include <string>
#include <vector>

namespace hazsim {

class PlannerSession {
public:
  //! The built-ins, then each plug-in in turn (InputError naming a library that cannot be loaded).
  explicit PlannerSession(const std::vector<std::string>& plugin_files = {});
  PlannerSession(const PlannerSession&) = delete;
  PlannerSession& operator=(const PlannerSession&) = delete;

  PlannerRegistry& registry() { return registry_; }
  const PlannerRegistry& registry() const { return registry_; }
  //! Loads one more plug-in into the registry.
  void load_plugin(const std::string& file);

private:
  std::vector<std::unique_ptr<PluginLibrary>> plugins_; // first: destroyed after the registry
  PlannerRegistry registry_ = PlannerRegistry::with_builtins();
};

} // namespace hazsim
