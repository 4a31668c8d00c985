#include "hazsim/session/experiment_session.hpp"

#include "hazsim/scenario/scenario_keys.hpp"
#include "hazsim/scenario/scenario_loader.hpp"
#include "hazsim/scenario/scenario_source.hpp"
#include "hazsim/session/recorded_scenario.hpp"

namespace hazsim {

Scenario read_command_scenario(const std::filesystem::path& scenario, PlannerSession& planners) {
  const ScenarioSource source = names_results(scenario) ? recorded_scenario_source(scenario)
                                                        : read_scenario_source(scenario);
  for (const std::string& file : scenario_python_files(source)) {
    planners.load_python(file);
  }
  return parse_scenario(source, planners.registry(), read_referenced_map);
}

std::unique_ptr<ExperimentSession> open_experiment_session(const std::filesystem::path& scenario,
                                                           const ExperimentFiles& files,
                                                           const PlannerSources& planners,
                                                           const ScenarioOverrides& overrides) {
  auto session = std::make_unique<ExperimentSession>(planners);
  session->loaded = load_experiment(read_command_scenario(scenario, session->planners), files, overrides);
  return session;
}

} // namespace hazsim
