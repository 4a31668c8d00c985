#include "hazsim/session/planner_session.hpp"

#include "hazsim/session/python_planners.hpp"

namespace hazsim {

PlannerSession::PlannerSession(const PlannerSources& sources) {
  for (const std::string& file : sources.plugins) {
    load_plugin(file);
  }
  for (const std::string& file : sources.python) {
    load_python(file);
  }
}

void PlannerSession::load_plugin(const std::string& file) {
  plugins_.push_back(std::make_unique<PluginLibrary>(file, registry_));
}

void PlannerSession::load_python(const std::string& file) {
  std::error_code error;
  std::filesystem::path key = std::filesystem::weakly_canonical(file, error); // one file by any path
  if (error) {
    key = file;
  }
  if (!python_files_.contains(key)) {
    load_python_planners(file, registry_);
    python_files_.insert(std::move(key));
  }
}

} // namespace hazsim
