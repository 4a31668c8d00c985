#pragma once
//! \file plugin.hpp
//! Planner plug-ins: a shared library built against libhazsim that exports
//! `extern "C" void hazsim_register_planners(hazsim::PlannerRegistry&)` (see examples/ and
//! docs/writing-a-planner.md). `hazsim sweep --plugin LIB` loads it before reading the scenario.

#include "hazsim/planners/planner_registry.hpp"

#include <filesystem>

namespace hazsim {

//! A loaded plug-in library. It must outlive the registry it registered into and every planner
//! made from it (their code lives in the library).
class PluginLibrary {
public:
  //! Loads the library and calls its entry point; UsageError when it cannot be loaded or has no
  //! entry point, or when it registers a name that is taken.
  PluginLibrary(const std::filesystem::path& file, PlannerRegistry& registry);
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

private:
  void* handle_ = nullptr;
};

} // namespace hazsim
