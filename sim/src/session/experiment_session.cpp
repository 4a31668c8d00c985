#include "hazsim/session/experiment_session.hpp"

#include "hazsim/scenario/scenario_keys.hpp"
#include "hazsim/scenario/scenario_source.hpp"

namespace hazsim {

std::unique_ptr<ExperimentSession> open_experiment_session(const std::filesystem::path& scenario,
                                                           const ExperimentFiles& files,
                                                           const PlannerSources& planners,
                                                           std::uint64_t runs_override,
                                                           std::optional<RecordsMode> records_override) {
  auto session = std::make_unique<ExperimentSession>(planners);
  // The scenario's own Python planners first: its [[planners]] may name them.
  for (const std::string& file : scenario_python_files(read_scenario_source(scenario))) {
    session->planners.load_python(file);
  }
  session->loaded = load_experiment(scenario, files, session->planners.registry(), runs_override, records_override);
  return session;
}

} // namespace hazsim
