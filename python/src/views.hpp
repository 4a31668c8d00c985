#pragma once
// Python views of what a planner is told — the map, the mission's start, a query and its random
// stream — pointing into memory hazsim owns. A view made for one call holds a Lease that ends when
// the call returns, so a planner that keeps a query and reads it later gets an error, not stale or
// freed memory. Arrays are copied on first access (read-only numpy arrays), so a planner may keep
// those.

#include "bindings.hpp"

#include "hazsim/core/rng.hpp"
#include "hazsim/map/graph.hpp"
#include "hazsim/planners/planner.hpp"

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace hazsim::python {

//! Whether the memory behind some views is still there.
class Lease {
public:
  explicit Lease(std::string what) : what_(std::move(what)) {}
  void end() { valid_ = false; }
  //! Raises RuntimeError once the lease has ended.
  void check() const;

private:
  std::string what_; // "this query": what the message names
  bool valid_ = true;
};

//! Ends a lease when the scope that handed out its views is left.
class LeaseScope {
public:
  explicit LeaseScope(std::shared_ptr<Lease> lease) : lease_(std::move(lease)) {}
  ~LeaseScope() { lease_->end(); }
  LeaseScope(const LeaseScope&) = delete;
  LeaseScope& operator=(const LeaseScope&) = delete;
  const std::shared_ptr<Lease>& lease() const { return lease_; }

private:
  std::shared_ptr<Lease> lease_;
};

//! `lease` may be null: the view is valid as long as `owner` (kept alive by the view) lives.
py::object graph_view(const Graph& graph, std::shared_ptr<const Lease> lease, py::object owner = py::none());
py::object start_view(const MissionStart& start, std::shared_ptr<const Lease> lease, py::object owner = py::none());
py::object query_view(const PlanningQuery& query, std::shared_ptr<const Lease> lease, py::object owner = py::none());

//! The C++ objects behind views (checked: TypeError for another object, RuntimeError after the lease).
const MissionStart& start_of(py::handle view);
const PlanningQuery& query_of(py::handle view);

//! The vertices one arc from `v` (out) or with an arc to `v` (in), in increasing index.
std::vector<VertexIndex> sorted_neighbours(const Graph& graph, VertexIndex v, bool out);

//! Read-only numpy copies: beliefs V × 5, survival V (float64), observed flags V (bool).
py::object beliefs_array(std::span<const DangerPmf> beliefs);
py::object survival_array(std::span<const double> survival);
py::object observed_array(std::span<const std::uint8_t> observed);

} // namespace hazsim::python
