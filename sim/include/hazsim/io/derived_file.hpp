#pragma once
//! \file derived_file.hpp
//! The one mechanism by which every derived file — a perception cache, a measured table, the
//! tempering exponents — is reused or built. Such a file has a layout (`filetype`, `version`) and
//! records the key of the inputs it was made from in its provenance (provenance.hpp). It is reused
//! while it is a readable file of its layout whose recorded key equals the key of what would be
//! written now; otherwise, or when forced, it is built and saved again. A file that cannot be read
//! counts as stale, never as an error: building replaces it.

#include "hazsim/core/error.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace hazsim {

//! The layout of a derived file, as its `filetype` and `version` attributes name it.
struct DerivedFileLayout {
  std::string_view filetype;
  std::int64_t version = 0;
};

//! A derived file's content and whether this call built it (false: it was reused).
template <class Content> struct Derived {
  Content content;
  bool rebuilt = false;
};

//! The inputs key `file` records when it is a readable file of `layout`; nothing otherwise (no
//! file, another layout or version, no provenance).
std::optional<std::string> recorded_inputs_key(const std::filesystem::path& file, const DerivedFileLayout& layout);

//! The content of `file` read by `load(file)` when it records `inputs_key` (and `force` is false);
//! otherwise `build()`, saved by `save(content, file)` (atomically, as every writer does).
template <class Load, class Build, class Save>
auto reuse_or_build(const std::filesystem::path& file, const DerivedFileLayout& layout, const std::string& inputs_key,
                    bool force, Load&& load, Build&& build, Save&& save) -> Derived<decltype(build())> {
  if (!force && recorded_inputs_key(file, layout) == inputs_key) {
    try {
      return {load(file), false};
    } catch (const InputError&) {
      // Its key is current but its content unreadable (cut short, say): built again below.
    }
  }
  Derived<decltype(build())> derived{std::forward<Build>(build)(), true};
  save(derived.content, file);
  return derived;
}

} // namespace hazsim
