#include "hazsim/io/derived_file.hpp"

#include "hazsim/io/h5.hpp"
#include "hazsim/io/provenance.hpp"

namespace hazsim {

std::optional<std::string> recorded_inputs_key(const std::filesystem::path& file, const DerivedFileLayout& layout) {
  std::error_code error;
  if (!std::filesystem::exists(file, error)) {
    return std::nullopt;
  }
  try {
    const h5::Node root = h5::open_layout(file, layout.filetype, layout.version);
    return read_provenance(root).inputs_key;
  } catch (const InputError&) {
    return std::nullopt;
  }
}

} // namespace hazsim
