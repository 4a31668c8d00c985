#include "hazsim/session/experiment_session.hpp"

#include "hazsim/scenario/scenario_keys.hpp"
#include "hazsim/scenario/scenario_loader.hpp"
#include "hazsim/scenario/scenario_source.hpp"
#include "hazsim/session/recorded_scenario.hpp"

namespace hazsim {

std::unique_ptr<ExperimentSession> open_experiment_session(const std::filesystem::path& scenario,
                                                           const ExperimentFiles& files,
                                                           const PlannerSources& planners,
                                                           std::uint64_t runs_override,
                                                           std::optional<RecordsMode> records_override) {
  auto session = std::make_unique<ExperimentSession>(planners);
  // A sweep's results stand for the scenario they recorded (session/recorded_scenario.hpp).
  const ScenarioSource source = names_results(scenario) ? recorded_scenario_source(scenario)
                                                        : read_scenario_source(scenario);
  // The scenario's own Python planners first: its [[planners]] may name them.
  for (const std::string& file : scenario_python_files(source)) {
    session->planners.load_python(file);
  }
  Scenario parsed = parse_scenario(source, session->planners.registry(), read_referenced_map);
  if (runs_override > 0) {
    parsed.runs = runs_override;
  }
  if (records_override) {
    parsed.records = *records_override;
  }
  session->loaded = load_experiment(std::move(parsed), files);
  return session;
}

} // namespace hazsim
