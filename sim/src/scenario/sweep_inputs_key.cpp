// The inputs key of an experiment's sweep: what must be equal for two sweeps to give equal results.

#include "hazsim/scenario/experiment.hpp"

#include "hazsim/core/hash.hpp"
#include "hazsim/core/library_fingerprint.hpp"
#include "hazsim/core/version.hpp"

#include <nlohmann/json.hpp>

namespace hazsim {

std::string sweep_inputs_key(const Experiment& experiment) {
  const PerceptionInputs& inputs = experiment.inputs();
  // The scenario by what it says, not by how its path was typed on the command line.
  nlohmann::json scenario = nlohmann::json::parse(resolved_scenario_json(experiment.scenario()));
  scenario.erase("file");
  std::string canonical = "hazsim-sweep-inputs v2\n";
  canonical += "hazsim " + std::string(build_info().version) + "\n";
  canonical += "library " + library_fingerprint() + "\n"; // any change of the code makes a sweep stale
  canonical += "scenario " + scenario.dump() + "\n";
  canonical += "dataset " + inputs.dataset->source_sha256() + "\n";
  canonical += "language " + (inputs.language ? inputs.language->provenance.inputs_key : std::string("none")) + "\n";
  canonical += "vision " + (inputs.vision ? inputs.vision->provenance.inputs_key : std::string("none")) + "\n";
  if (inputs.tempering) { // only then: the key of a sweep without VLt-k is what it was
    canonical += "tempering " + inputs.tempering->provenance.inputs_key + "\n";
  }
  return sha256_bytes(canonical);
}

} // namespace hazsim
