#include "hazsim/core/library_fingerprint.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/hash.hpp"

#include <dlfcn.h>

namespace hazsim {

const std::string& library_fingerprint() {
  static const std::string fingerprint = [] {
    Dl_info info{};
    if (dladdr(reinterpret_cast<const void*>(&library_fingerprint), &info) == 0 || info.dli_fname == nullptr) {
      return std::string("unknown");
    }
    try {
      return sha256_file(info.dli_fname);
    } catch (const InputError&) {
      return std::string("unknown");
    }
  }();
  return fingerprint;
}

} // namespace hazsim
