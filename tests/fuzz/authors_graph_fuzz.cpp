// The authors' graph text format: a vertex file (`ID X Y`) and an edge file (`ID v1 v2`). The
// input holds both, split at its first NUL byte (no NUL: an empty edge file). An accepted map is
// checked like a node-link one, its export included.
#include "fuzz_support.hpp"
#include "map_check.hpp"

#include "hazsim/map/map_formats.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input = hazsim::fuzz::as_text(data, size);
  const auto split = input.find('\0');
  const std::string_view vertices = input.substr(0, split);
  const std::string_view edges = split == std::string_view::npos ? std::string_view{} : input.substr(split + 1);
  static const auto vertex_file = hazsim::fuzz::scratch_file("-VGraph.txt");
  static const auto edge_file = hazsim::fuzz::scratch_file("-EGraph.txt");
  hazsim::fuzz::write_bytes(vertex_file, vertices);
  hazsim::fuzz::write_bytes(edge_file, edges);
  hazsim::fuzz::expect_clean([&] { hazsim::fuzz::check_accepted_map(hazsim::read_authors_graph(vertex_file, edge_file)); });
  return 0;
}
