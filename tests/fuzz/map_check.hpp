#pragma once
// What the map fuzz targets check about a map a reader accepted: every invariant the rest of
// hazsim relies on, and that an export reads back as the same map. A broken invariant aborts
// (a finding), just as a crash or a sanitizer report does.

#include "hazsim/map/graph.hpp"

namespace hazsim::fuzz {

//! Checks `graph` and its node-link round trip; aborts on a violation.
void check_accepted_map(const Graph& graph);

} // namespace hazsim::fuzz
