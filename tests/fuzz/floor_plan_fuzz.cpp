// Floor plans (`hazsim map from-plan PLAN.geojson`): the GeoJSON reader, the geometry checks and,
// for an accepted plan, its map's invariants and export read back.
#include "fuzz_support.hpp"
#include "map_check.hpp"

#include "hazsim/map/floor_plan.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hazsim::fuzz::expect_clean([&] {
    const hazsim::FloorPlan plan = hazsim::parse_floor_plan(std::string(hazsim::fuzz::as_text(data, size)), "fuzz.geojson");
    hazsim::fuzz::check_accepted_map(hazsim::floor_plan_map(plan, "fuzz.geojson"));
  });
  return 0;
}
