#include "hazsim/planners/plugin.hpp"

#include "hazsim/core/error.hpp"

#include <dlfcn.h>

#include <stdexcept>

namespace hazsim {

PluginLibrary::PluginLibrary(const std::filesystem::path& file, PlannerRegistry& registry) {
  // An explicit path: dlopen would otherwise search the library path for a bare name.
  const std::filesystem::path path = file.has_parent_path() ? file : std::filesystem::path(".") / file;
  handle_ = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle_) {
    const char* reason = dlerror();
    throw UsageError(file.string() + ": cannot load the plug-in: " + (reason ? reason : "unknown reason"));
  }
  auto* entry = reinterpret_cast<PluginEntryPoint>(dlsym(handle_, kPluginEntryPoint));
  if (!entry) {
    dlclose(handle_);
    handle_ = nullptr;
    throw UsageError(file.string() + ": not a hazsim plug-in (no symbol " + std::string(kPluginEntryPoint) + ")");
  }
  try {
    entry(registry);
  } catch (const std::invalid_argument& error) {
    throw UsageError(file.string() + ": " + error.what());
  }
}

PluginLibrary::~PluginLibrary() {
  if (handle_) {
    dlclose(handle_);
  }
}

} // namespace hazsim
