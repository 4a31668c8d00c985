#include "hazsim/io/provenance.hpp"

namespace hazsim {

void write_provenance(const h5::Node& root, const Provenance& provenance) {
  root.set_attribute("provenance_dataset_sha256", provenance.dataset_sha256);
  root.set_attribute("provenance_embeddings_sha256", provenance.embeddings_sha256);
  root.set_attribute("provenance_git_revision", provenance.git_revision);
  root.set_attribute("provenance_inputs_key", provenance.inputs_key);
}

Provenance read_provenance(const h5::Node& root) {
  return Provenance{root.string_attribute("provenance_dataset_sha256"),
                    root.string_attribute("provenance_embeddings_sha256"),
                    root.string_attribute("provenance_git_revision"),
                    root.string_attribute("provenance_inputs_key")};
}

} // namespace hazsim
