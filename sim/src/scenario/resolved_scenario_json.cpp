// The resolved scenario as JSON: what results.h5 records and what a sweep's inputs key hashes.

#include "hazsim/scenario/scenario.hpp"
#include "hazsim/scenario/scenario_keys.hpp"

#include "hazsim/core/hash.hpp"

#include <nlohmann/json.hpp>

namespace hazsim {

std::string resolved_scenario_json(const Scenario& scenario) {
  using json = nlohmann::ordered_json;
  const Graph& graph = scenario.graph;
  const auto ids = [&](const std::vector<VertexIndex>& vertices) {
    json list = json::array();
    for (VertexIndex v : vertices) {
      list.push_back(graph.vertex(v).id);
    }
    return list;
  };
  json document;
  document["name"] = scenario.name;
  document["description"] = scenario.description;
  document["file"] = scenario.file.string();
  document["sha256"] = sha256_bytes(scenario.text);
  for (const ScenarioKey& key : scenario_keys()) { // every value the file sets (scenario_keys.hpp)
    document[std::string(key.name)] = key.resolved(scenario);
  }
  document["map"] = scenario.map_source;
  document["vertices"] = graph.vertex_count();
  document["starts"] = ids(scenario.starts);
  document["exits"] = ids(graph.exits());
  json segments = json::array();
  for (const SegmentSpec& segment : scenario.segments) {
    segments.push_back({{"name", segment.name}, {"vertices", ids(segment.vertices)}, {"scenes", segment.scenes}});
  }
  document["segments"] = segments;
  json planners = json::array();
  for (const PlannerSpec& planner : scenario.planners) {
    json modalities = json::array();
    for (const Modality& modality : planner.modalities) {
      modalities.push_back(modality.name());
    }
    json parameters = json::object();
    for (const auto& [key, value] : planner.parameters.as_text()) {
      parameters[key] = value;
    }
    planners.push_back(
        {{"label", planner.label}, {"planner", planner.name}, {"parameters", parameters}, {"modalities", modalities}});
  }
  document["planners"] = planners;
  document["baseline"] = scenario.baseline;
  document["fusion"] = {{"likelihood_floor", scenario.fusion.likelihood_floor}};
  return document.dump();
}

} // namespace hazsim
