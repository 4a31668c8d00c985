// The layout stamp every hazsim HDF5 file carries (h5.hpp: stamp_layout, require_layout,
// open_layout): the attributes `filetype` and `version` at the root.
#include "hazsim/io/h5.hpp"

#include "hazsim/core/error.hpp"

#include <string>

namespace hazsim::h5 {

void stamp_layout(const Node& root, std::string_view filetype, std::int64_t version) {
  root.set_attribute("filetype", filetype);
  root.set_attribute("version", version);
}

void require_layout(const Node& root, std::string_view filetype, std::int64_t version) {
  if (!root.has_attribute("filetype")) {
    throw InputError(root.file_name(), "", "not a " + std::string(filetype) + " file (no 'filetype' attribute)");
  }
  const std::string actual = root.string_attribute("filetype");
  if (actual != filetype) {
    throw InputError(root.file_name(), "",
                     "is a '" + actual + "' file, expected '" + std::string(filetype) + "'");
  }
  const std::int64_t actual_version = root.has_attribute("version") ? root.int_attribute("version") : -1;
  if (actual_version != version) {
    throw InputError(root.file_name(), "",
                     "layout version " + std::to_string(actual_version) + ", this hazsim reads version " +
                         std::to_string(version) + " (rebuild it with this hazsim)");
  }
}

Node open_layout(const std::filesystem::path& path, std::string_view filetype, std::int64_t version) {
  Node root = Node::open_file(path);
  require_layout(root, filetype, version);
  return root;
}

} // namespace hazsim::h5
