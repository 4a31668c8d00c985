#include "hazsim/perception/cache_checks.hpp"

#include "hazsim/core/error.hpp"

#include <fmt/format.h>

namespace hazsim {

void require_cache_file(const std::filesystem::path& file, std::string_view what, std::string_view command) {
  if (!std::filesystem::exists(file)) {
    throw UsageError(fmt::format("no {} cache at {}: run `{}` first (or pass its file)", what, file.string(), command));
  }
}

void require_same_dataset(const std::filesystem::path& file, const Provenance& provenance, const Dataset& dataset) {
  if (provenance.dataset_sha256 != dataset.source_sha256()) {
    throw InputError(file.string(), "provenance_dataset_sha256",
                     fmt::format("made from another dataset ({}…, this one is {}…); rebuild it",
                                 provenance.dataset_sha256.substr(0, 12), dataset.source_sha256().substr(0, 12)));
  }
}

} // namespace hazsim
