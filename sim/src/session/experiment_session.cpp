#include "hazsim/session/experiment_session.hpp"

namespace hazsim {

std::unique_ptr<ExperimentSession> open_experiment_session(const std::filesystem::path& scenario,
                                                           const ExperimentFiles& files,
                                                           const std::vector<std::string>& plugin_files,
                                                           std::uint64_t runs_override,
                                                           std::optional<RecordsMode> records_override) {
  auto session = std::make_unique<ExperimentSession>(plugin_files);
  session->loaded = load_experiment(scenario, files, session->planners.registry(), runs_override, records_override);
  return session;
}

} // namespace hazsim
