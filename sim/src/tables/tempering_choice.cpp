#include "hazsim/tables/tempering_choice.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/paths.hpp"

#include <fmt/format.h>

#include <filesystem>

namespace hazsim {

TemperingChoice choose_tempering(const std::string& explicit_file, const VisionCache& vision,
                                 const LanguageCache& language, double likelihood_floor) {
  TemperingChoice choice;
  if (!explicit_file.empty()) {
    FusionTempering tempering = FusionTempering::load(explicit_file);
    if (const std::string reason = tempering.mismatch(vision.provenance.inputs_key, language.provenance.inputs_key, likelihood_floor); !reason.empty()) {
      throw InputError(explicit_file, "", reason + ": refit with `hazsim perceive tempering`");
    }
    choice.tempering = std::move(tempering);
    choice.file = explicit_file;
    return choice;
  }
  const std::filesystem::path file = paths::default_fusion_tempering();
  std::error_code error;
  if (!std::filesystem::exists(file, error)) {
    choice.note = fmt::format("no tempering file at {} (run `hazsim perceive tempering`, or pass --tempering FILE)",
                              file.string());
    return choice;
  }
  FusionTempering tempering;
  try {
    tempering = FusionTempering::load(file);
  } catch (const InputError& unreadable) { // written by another hazsim, or cut short: stale, not fatal
    choice.note = fmt::format("{} cannot be used ({}): run `hazsim perceive tempering`", file.string(), unreadable.what());
    return choice;
  }
  if (const std::string reason = tempering.mismatch(vision.provenance.inputs_key, language.provenance.inputs_key, likelihood_floor); !reason.empty()) {
    choice.note = fmt::format("{} is stale ({}): run `hazsim perceive tempering`", file.string(), reason);
    return choice;
  }
  choice.tempering = std::move(tempering);
  choice.file = file.string();
  return choice;
}

void describe_tempering_choice(CacheSources& sources, const TemperingChoice& choice) {
  if (choice.tempering) {
    describe_tempering(sources, *choice.tempering, choice.file);
  } else {
    sources.tempering_file.clear();
    sources.tempering_inputs_key.clear();
    sources.tempering_note = choice.note;
  }
}

} // namespace hazsim
