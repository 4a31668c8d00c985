#include "hazsim/session/planner_session.hpp"

namespace hazsim {

PlannerSession::PlannerSession(const std::vector<std::string>& plugin_files) {
  for (const std::string& file : plugin_files) {
    load_plugin(file);
  }
}

void PlannerSession::load_plugin(const std::string& file) {
  plugins_.push_back(std::make_unique<PluginLibrary>(file, registry_));
}

} // namespace hazsim
