// Node-link JSON maps (`hazsim map info FILE.json`, a scenario's [map] file): the parser, the
// checks of GraphBuilder, and for an accepted map its statistics and its export read back.
#include "fuzz_support.hpp"
#include "map_check.hpp"

#include "hazsim/map/map_formats.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hazsim::fuzz::expect_clean([&] {
    const hazsim::Graph graph = hazsim::parse_node_link(std::string(hazsim::fuzz::as_text(data, size)), "fuzz.json");
    hazsim::fuzz::check_accepted_map(graph);
  });
  return 0;
}
