// The inputs key of an experiment's sweep: what must be equal for two sweeps to give equal results.

#include "hazsim/scenario/experiment.hpp"
#include "hazsim/scenario/scenario_keys.hpp"

#include "hazsim/core/hash.hpp"
#include "hazsim/core/library_fingerprint.hpp"
#include "hazsim/core/version.hpp"

#include <nlohmann/json.hpp>

namespace hazsim {

std::string sweep_inputs_key(const Experiment& experiment) {
  const PerceptionInputs& inputs = experiment.inputs();
  const Scenario& scenario = experiment.scenario();
  // The scenario by what it says, not by how its path was typed on the command line: its text
  // (merged, with `extends`) and the map it names, by content. Every other value of the resolved scenario follows from those two and from the code,
  // which the library's fingerprint covers; so the resolved scenario (whose vertex lists make it
  // megabytes on a large map) is not copied here. The values a command line may override are
  // added as they were resolved.
  nlohmann::ordered_json settings = nlohmann::ordered_json::object();
  add_resolved_keys(scenario, settings);
  settings["baseline"] = scenario.baseline;
  settings["compare"] = scenario.comparisons;
  std::string canonical = "hazsim-sweep-inputs v3\n";
  canonical += "hazsim " + std::string(build_info().version) + "\n";
  canonical += "library " + library_fingerprint() + "\n"; // any change of the code makes a sweep stale
  canonical += "scenario " + sha256_bytes(scenario.text) + "\n";
  // By content alone: a map file named by another path is the same map. A resolver that gives no
  // content key (none of hazsim's) is keyed by what it says the map was read from.
  canonical += "map " + (scenario.map_content_key.empty() ? scenario.map_source : scenario.map_content_key) + "\n";
  canonical += "settings " + settings.dump() + "\n";
  canonical += "dataset " + inputs.dataset->source_sha256() + "\n";
  canonical += "language " + (inputs.language ? inputs.language->provenance.inputs_key : std::string("none")) + "\n";
  canonical += "vision " + (inputs.vision ? inputs.vision->provenance.inputs_key : std::string("none")) + "\n";
  if (inputs.tempering) { // only then: the key of a sweep without VLt-k is what it was
    canonical += "tempering " + inputs.tempering->provenance.inputs_key + "\n";
  }
  return sha256_bytes(canonical);
}

} // namespace hazsim
