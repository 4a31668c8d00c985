#include "hazsim/session/experiment_session.hpp"

#include "hazsim/scenario/scenario_keys.hpp"
#include "hazsim/scenario/scenario_loader.hpp"
#include "hazsim/scenario/scenario_source.hpp"
#include "hazsim/session/recorded_scenario.hpp"

namespace hazsim {

namespace {

void load_python_files(const ScenarioSource& source, PlannerSession& planners) {
  for (const std::string& file : scenario_python_files(source)) {
    planners.load_python(file);
  }
}

} // namespace

void load_scenario_python(const std::filesystem::path& scenario, PlannerSession& planners) {
  load_python_files(read_scenario_source(scenario), planners);
}

Scenario read_command_scenario(const std::filesystem::path& scenario, PlannerSession& planners) {
  const ScenarioSource source = names_results(scenario) ? recorded_scenario_source(scenario)
                                                        : read_scenario_source(scenario);
  load_python_files(source, planners);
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
