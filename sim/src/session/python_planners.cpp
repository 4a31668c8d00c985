#include "hazsim/session/python_planners.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/paths.hpp"

#include <dlfcn.h>
#include <fmt/format.h>

#include <algorithm>
#include <mutex>

namespace hazsim {
namespace fs = std::filesystem;

std::vector<fs::path> python_host_candidates(const fs::path& library_directory) {
  std::vector<fs::path> candidates{library_directory / "python" / "hazsim" / kPythonHostLibrary,
                                   library_directory / "python3" / "dist-packages" / "hazsim" / kPythonHostLibrary};
  std::error_code error;
  std::vector<fs::path> versioned; // python3.X/site-packages, highest X last after sorting
  for (fs::directory_iterator it(library_directory, error), end; !error && it != end; it.increment(error)) {
    if (it->path().filename().string().starts_with("python3.")) {
      versioned.push_back(it->path() / "site-packages" / "hazsim" / kPythonHostLibrary);
    }
  }
  std::sort(versioned.begin(), versioned.end());
  candidates.insert(candidates.end(), versioned.begin(), versioned.end());
  return candidates;
}

namespace {

// The host, loaded once per process (it holds the one interpreter) and never unloaded: the
// planners it registers keep Python objects until the process ends.
PythonHostEntryPoint python_host() {
  static std::once_flag loaded;
  static PythonHostEntryPoint entry = nullptr;
  static std::string failure;
  std::call_once(loaded, [] {
    const std::vector<fs::path> candidates = python_host_candidates(paths::library_directory());
    std::error_code error;
    const auto found = std::find_if(candidates.begin(), candidates.end(),
                                    [&](const fs::path& file) { return fs::is_regular_file(file, error); });
    if (found == candidates.end()) {
      std::vector<std::string> searched;
      for (const fs::path& file : candidates) {
        searched.push_back(file.string());
      }
      failure = fmt::format("Python planners need hazsim's Python module, which this build does not have (no {}; "
                            "searched {}): build with -DHAZSIM_PYTHON_MODULE=ON",
                            kPythonHostLibrary, fmt::join(searched, ", "));
      return;
    }
    // RTLD_GLOBAL: the host brings libpython, whose symbols the module it imports expects to find.
    void* handle = dlopen(found->c_str(), RTLD_NOW | RTLD_GLOBAL);
    if (!handle) {
      const char* reason = dlerror();
      failure = fmt::format("{}: cannot load hazsim's Python host: {}", found->string(), reason ? reason : "unknown");
      return;
    }
    entry = reinterpret_cast<PythonHostEntryPoint>(dlsym(handle, kPythonHostEntryPoint));
    if (!entry) {
      failure = fmt::format("{}: not hazsim's Python host (no symbol {})", found->string(), kPythonHostEntryPoint);
    }
  });
  if (!entry) {
    throw UsageError(failure);
  }
  return entry;
}

PythonHostEntryPoint& python_runner() {
  static PythonHostEntryPoint runner = nullptr;
  return runner;
}

} // namespace

void use_python_runner(PythonHostEntryPoint runner) { python_runner() = runner; }

void load_python_planners(const fs::path& file, PlannerRegistry& registry) {
  std::error_code error;
  if (!fs::is_regular_file(file, error)) {
    throw InputError(file.string(), "", "no such Python file of planners (named by --python or a scenario's `python`)");
  }
  const PythonHostEntryPoint run = python_runner() ? python_runner() : python_host();
  run(registry, fs::absolute(file).c_str());
}

} // namespace hazsim
