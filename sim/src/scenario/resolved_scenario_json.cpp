// The resolved scenario as JSON: what results.h5 records and what a sweep's inputs key hashes.

#include "hazsim/scenario/scenario.hpp"

#include "hazsim/core/paths.hpp"
#include "hazsim/scenario/scenario_keys.hpp"

#include "hazsim/core/hash.hpp"

#include <nlohmann/json.hpp>

namespace hazsim {
namespace {

nlohmann::ordered_json parameters_json(const LinearSpreadParameters& parameters) {
  nlohmann::ordered_json json{{"growth_mean", parameters.growth_mean},
                              {"growth_sd", parameters.growth_sd},
                              {"spread_mean", parameters.spread_mean},
                              {"spread_sd", parameters.spread_sd}};
  json["initial"] = parameters.initial ? nlohmann::ordered_json(*parameters.initial) : nlohmann::ordered_json("image");
  return json;
}

nlohmann::ordered_json delay_json(SpreadDelay delay, const SpreadDelayParameters& parameters) {
  switch (delay) {
  case SpreadDelay::exponential: return {{"rate", parameters.rate}};
  case SpreadDelay::lognormal: return {{"delay_median", parameters.median}, {"delay_sigma", parameters.sigma}};
  case SpreadDelay::speed: return {{"spread_speed", parameters.speed}};
  }
  return nullptr;
}

// ignition-spread as resolved: the delays of every segment, the ignitions, the growth schedule.
nlohmann::ordered_json resolved_ignition_json(const Scenario& scenario) {
  const IgnitionSpreadSpec& ignition = scenario.hazard.ignition;
  nlohmann::ordered_json json{{"model", kHazardModelWords.name(scenario.hazard.model)},
                              {"delay", kSpreadDelayWords.name(ignition.delay)}};
  if (ignition.ignition_segment) {
    json["ignition_segment"] = ignition.ignition_segment_name;
    json["ignition_count"] = ignition.ignition_count;
  } else {
    nlohmann::ordered_json ids = nlohmann::ordered_json::array();
    for (const VertexIndex v : ignition.ignitions) {
      ids.push_back(scenario.graph.vertex(v).id);
    }
    json["ignitions"] = ids;
  }
  nlohmann::ordered_json stages = nlohmann::ordered_json::array();
  for (const auto& [since, level] : ignition.stages) {
    stages.push_back({since, level});
  }
  json["stages"] = stages;
  nlohmann::ordered_json per_segment = nlohmann::ordered_json::object();
  for (std::size_t s = 0; s < scenario.segments.size(); ++s) {
    per_segment[scenario.segments[s].name] = delay_json(ignition.delay, ignition.segment[s]);
  }
  json["segments"] = per_segment;
  return json;
}

// The hazard as resolved: the model, its step and the distributions of every segment.
nlohmann::ordered_json resolved_levels_json(const Scenario& scenario) {
  if (scenario.hazard.model == HazardModel::static_hazard) {
    return {{"model", "static"}};
  }
  if (scenario.hazard.model == HazardModel::ignition_spread) {
    return resolved_ignition_json(scenario);
  }
  const HazardSpec& hazard = scenario.hazard;
  const std::vector<SegmentSpec>& segments = scenario.segments;
  nlohmann::ordered_json json{{"model", kHazardModelWords.name(hazard.model)},
                              {"step", hazard.step},
                              {"kind", kHazardKindWords.name(hazard.kind)}};
  nlohmann::ordered_json per_segment = nlohmann::ordered_json::object();
  for (std::size_t s = 0; s < segments.size(); ++s) {
    per_segment[segments[s].name] = parameters_json(hazard.segment[s]);
  }
  json["segments"] = per_segment;
  return json;
}

// The model's keys, then the closures (the ids of what closes, `at` or `level`, `told`) and `known`.
nlohmann::ordered_json resolved_hazard_json(const Scenario& scenario) {
  nlohmann::ordered_json json = resolved_levels_json(scenario);
  const Graph& graph = scenario.graph;
  nlohmann::ordered_json closures = nlohmann::ordered_json::array();
  for (const ClosureSpec& closure : scenario.hazard.closures) {
    nlohmann::ordered_json entry;
    if (closure.target == ClosureTarget::link) {
      entry["link"] = {graph.vertex(closure.vertex).id, graph.vertex(closure.other).id};
    } else {
      entry[std::string(kClosureTargetWords.name(closure.target))] = graph.vertex(closure.vertex).id;
    }
    if (closure.at) {
      entry["at"] = *closure.at;
    } else {
      entry["level"] = *closure.level;
    }
    entry["told"] = closure.told;
    closures.push_back(entry);
  }
  // Written only when set, so that the inputs of a scenario without them stay as they were.
  if (!closures.empty()) {
    json["closures"] = closures;
  }
  if (scenario.hazard.known) {
    json["known"] = true;
  }
  return json;
}

} // namespace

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
  document["file"] = paths::portable(scenario.file); // the same in every checkout
  document["sha256"] = sha256_bytes(scenario.text);
  add_resolved_keys(scenario, document); // every value the file sets (scenario_keys.hpp)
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
  if (!scenario.comparisons.empty()) { // absent without comparisons, so that other inputs stay as they were
    document["compare"] = scenario.comparisons;
  }
  document["fusion"] = {{"likelihood_floor", scenario.fusion.likelihood_floor}};
  if (!scenario.hazard.is_frozen()) { // absent for the static model, so that its inputs stay as they were
    document["hazard"] = resolved_hazard_json(scenario);
  }
  return document.dump();
}

} // namespace hazsim
