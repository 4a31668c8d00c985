#pragma once
//! \file planner_registry.hpp
//! Planners by name: each registered with a one-line description, its declared parameters
//! (planner_parameters.hpp) and a factory. Built-ins: `risk-aware`, `shortest-path`, `hindsight`,
//! `spatial`, `pomcp`, `forecast` and `optimal`; plug-ins add their own through the C entry point `hazsim_register_planners`
//! (plugin.hpp).

#include "hazsim/planners/planner.hpp"
#include "hazsim/planners/planner_metrics.hpp"
#include "hazsim/planners/planner_parameters.hpp"

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

//! Makes a planner from its resolved parameters (every declared key present and checked). It may
//! throw PlannerParameterError for a combination of values the declarations cannot express.
using PlannerFactory = std::function<std::unique_ptr<Planner>(const PlannerParameters&)>;

//! Checks resolved parameters against the map they will plan on (a metric the map cannot give);
//! throws PlannerParameterError naming the key. Optional.
using PlannerMapCheck = std::function<void(const Graph&, const PlannerParameters&)>;

//! What the registry knows of one planner.
struct PlannerInfo {
  std::string name;
  std::string description; //!< one line
  std::vector<ParameterSpec> parameters;
  PlannerFactory factory;
  PlannerMapCheck map_check; //!< may be empty
  std::vector<MetricSpec> metrics; //!< what report_metrics reports after each mission; may be empty
};

class PlannerRegistry {
public:
  //! A registry holding the built-in planners.
  static PlannerRegistry with_builtins();

  //! Registers a planner; std::invalid_argument if the name is taken or empty, there is no
  //! factory, a parameter is declared twice, a default is outside its own declaration, or a
  //! metric's name is not a lowercase identifier or is declared twice.
  void add(std::string name, std::string description, std::vector<ParameterSpec> parameters, PlannerFactory factory,
           PlannerMapCheck map_check = {}, std::vector<MetricSpec> metrics = {});
  bool contains(std::string_view name) const { return entries_.find(name) != entries_.end(); }
  //! Registered names, sorted.
  std::vector<std::string> names() const;
  //! The planner `name`, which must be registered (std::out_of_range otherwise).
  const PlannerInfo& info(std::string_view name) const;

  //! Checks `given` against the planner's declarations and fills in the defaults, without making
  //! a planner (resolve_parameters).
  PlannerParameters resolve(std::string_view name, const PlannerParameters& given) const;
  //! Runs the planner's map check, if it has one (PlannerParameterError for a misfit).
  void check_map(std::string_view name, const Graph& graph, const PlannerParameters& resolved) const;
  //! Makes the planner `name` from resolved (or given) parameters.
  std::unique_ptr<Planner> create(std::string_view name, const PlannerParameters& parameters) const;

private:
  std::map<std::string, PlannerInfo, std::less<>> entries_;
};

//! The C symbol a plug-in library exports: `extern "C" void hazsim_register_planners(hazsim::PlannerRegistry&)`.
inline constexpr const char* kPluginEntryPoint = "hazsim_register_planners";
using PluginEntryPoint = void (*)(PlannerRegistry&);

} // namespace hazsim
