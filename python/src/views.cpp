#include "views.hpp"

#include "hazsim/map/path_search.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

namespace hazsim::python {

void Lease::check() const {
  if (!valid_) {
    throw std::runtime_error(what_ + " was valid only during the call that received it (copy what you need, "
                                     "e.g. numpy.array(query.beliefs))");
  }
}

namespace {

template <class T> py::array_t<T> frozen(py::array_t<T> array) {
  array.attr("setflags")(py::arg("write") = false);
  return array;
}

// A read-only numpy copy of `values`.
template <class T> py::array_t<T> frozen_copy(std::span<const T> values) {
  py::array_t<T> array(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), array.mutable_data());
  return frozen(array);
}

// A view of a `Target` hazsim owns, with the lease that says it is still there and the owner that
// keeps it alive (a Scenario, an Env), or None.
template <class Target> struct ViewOf {
  Target* target = nullptr;
  std::shared_ptr<const Lease> lease;
  py::object owner;
  void check() const {
    if (lease) {
      lease->check();
    }
  }
  Target& get() const {
    check();
    return *target;
  }
};

template <class View, class Target>
py::object make_view(Target& target, std::shared_ptr<const Lease> lease, py::object owner) {
  View view;
  view.target = &target;
  view.lease = std::move(lease);
  view.owner = std::move(owner);
  return py::cast(std::move(view));
}

struct GraphView : ViewOf<const Graph> {
  VertexIndex vertex(std::int64_t v) const {
    if (v < 0 || static_cast<std::uint64_t>(v) >= get().vertex_count()) {
      throw py::index_error("vertex index " + std::to_string(v) + " is outside 0.." +
                            std::to_string(get().vertex_count() - 1));
    }
    return static_cast<VertexIndex>(v);
  }
  std::vector<VertexIndex> neighbours(std::int64_t v, bool out) const {
    return sorted_neighbours(get(), vertex(v), out);
  }
  // Arcs from every vertex to the nearest of `exits`, breadth-first backwards along the arcs.
  py::list hops_to(const std::vector<VertexIndex>& exits) const {
    const Graph& g = get();
    constexpr std::uint32_t unreached = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> hops(g.vertex_count(), unreached);
    std::vector<VertexIndex> queue;
    for (VertexIndex e : exits) {
      if (hops[vertex(e)] == unreached) {
        hops[e] = 0;
        queue.push_back(e);
      }
    }
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const VertexIndex v = queue[head];
      for (ArcIndex a : g.in_arcs(v)) {
        const VertexIndex u = g.arc(a).source;
        if (hops[u] == unreached) {
          hops[u] = hops[v] + 1;
          queue.push_back(u);
        }
      }
    }
    py::list result;
    for (std::uint32_t h : hops) {
      result.append(h == unreached ? py::object(py::none()) : py::object(py::int_(h)));
    }
    return result;
  }
};

struct StartView : ViewOf<const MissionStart> {};
struct RandomView : ViewOf<RandomStream> {};
struct ObservationsView : ViewOf<const ObservationSimulator> {};

struct QueryView : ViewOf<const PlanningQuery> {
  // Copies made on first access.
  mutable py::object beliefs, survival, observed, changed, observed_at, closed, closed_arcs;
};

py::tuple vertex_tuple(std::span<const VertexIndex> vertices) {
  py::tuple result(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    result[i] = vertices[i];
  }
  return result;
}

py::array_t<double> pmf_array(const DangerPmf& pmf) { return frozen_copy(std::span<const double>(pmf)); }

template <class View> py::object cached(py::object& slot, const View& view, py::object (*make)(const View&)) {
  view.check();
  if (!slot) {
    slot = make(view);
  }
  return slot;
}

void bind_graph(py::module_& module) {
  py::class_<GraphView>(module, "Graph", "A building map: vertices 0..V−1 (ids as written in the map file) and arcs")
      .def_property_readonly("vertex_count", [](const GraphView& g) { return g.get().vertex_count(); })
      .def("__len__", [](const GraphView& g) { return g.get().vertex_count(); })
      .def_property_readonly("arc_count", [](const GraphView& g) { return g.get().arc_count(); })
      .def_property_readonly("directed", [](const GraphView& g) { return g.get().directed(); })
      .def_property_readonly("exits", [](const GraphView& g) { return vertex_tuple(g.get().exits()); },
                             "the exits, in increasing index")
      .def_property_readonly("ids",
                             [](const GraphView& g) {
                               std::vector<std::string> ids;
                               for (const Vertex& v : g.get().vertices()) {
                                 ids.push_back(v.id);
                               }
                               return ids;
                             })
      .def("id", [](const GraphView& g, std::int64_t v) { return g.get().vertex(g.vertex(v)).id; },
           "the id of vertex v as written in the map")
      .def("index",
           [](const GraphView& g, const std::string& id) {
             const std::optional<VertexIndex> v = g.get().find(id);
             if (!v) {
               throw py::key_error("no vertex with id '" + id + "'");
             }
             return *v;
           },
           "the index of the vertex with this id (KeyError if there is none)")
      .def("is_exit", [](const GraphView& g, std::int64_t v) { return g.get().is_exit(g.vertex(v)); })
      .def("out_neighbours", [](const GraphView& g, std::int64_t v) { return g.neighbours(v, true); },
           "the vertices one arc from v, in increasing index")
      .def("in_neighbours", [](const GraphView& g, std::int64_t v) { return g.neighbours(v, false); },
           "the vertices with an arc to v, in increasing index")
      .def("hops_to_exits",
           [](const GraphView& g, const std::optional<std::vector<VertexIndex>>& exits) {
             return g.hops_to(exits ? *exits : g.get().exits());
           },
           py::arg("exits") = py::none(),
           "arcs from every vertex to the nearest exit (of `exits`, default the map's), None where none is reachable: "
           "a list indexed by vertex")
      .def("arc_length",
           [](const GraphView& g, std::int64_t v, std::int64_t w) {
             const std::optional<ArcIndex> a = g.get().find_arc(g.vertex(v), g.vertex(w));
             if (!a) {
               throw py::key_error("no arc " + std::to_string(v) + " → " + std::to_string(w));
             }
             return g.get().arc(*a).length;
           },
           "the length of the arc v → w (metres, or 1 on a map without lengths)")
      .def("position",
           [](const GraphView& g, std::int64_t v) -> py::object {
             const Vertex& vertex = g.get().vertex(g.vertex(v));
             return vertex.has_position ? py::make_tuple(vertex.x, vertex.y) : py::object(py::none());
           },
           "(x, y) in metres, or None when the map gives no position")
      .def("cheapest_to_exits",
           [](const GraphView& g, const std::vector<double>& entry_cost,
              const std::optional<std::vector<VertexIndex>>& exits) {
             const Graph& graph = g.get();
             if (entry_cost.size() != graph.vertex_count()) {
               throw py::value_error("cheapest_to_exits: one entry cost per vertex (" +
                                     std::to_string(graph.vertex_count()) + "), not " +
                                     std::to_string(entry_cost.size()));
             }
             if (std::any_of(entry_cost.begin(), entry_cost.end(), [](double c) { return !(c >= 0); })) {
               throw py::value_error("cheapest_to_exits: entry costs are ≥ 0 (no NaN)");
             }
             const std::vector<VertexIndex> targets = exits ? *exits : graph.exits();
             for (VertexIndex v : targets) {
               g.vertex(v);
             }
             TargetSearch search; // the built-in planners' own search (map/path_search.hpp)
             search.run_vertex_costs(graph, entry_cost, targets);
             py::array_t<double> cost(static_cast<py::ssize_t>(graph.vertex_count()));
             py::array_t<std::uint32_t> arcs(static_cast<py::ssize_t>(graph.vertex_count()));
             for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
               cost.mutable_data()[v] = search.cost(v);
               arcs.mutable_data()[v] = search.arcs(v);
             }
             return py::make_tuple(frozen(cost), frozen(arcs));
           },
           py::arg("entry_cost"), py::arg("exits") = py::none(),
           "(cost, arcs): per vertex, the least total entry cost of a way to an exit (of `exits`, default the "
           "map's; entering w costs entry_cost[w], the exit's own included, the start's not; inf where none is "
           "reachable) and its arcs (ties: fewest arcs), by the search the built-in planners use")
      .def("arcs",
           [](const GraphView& g) {
             const Graph& graph = g.get();
             py::array_t<std::uint32_t> source(static_cast<py::ssize_t>(graph.arc_count()));
             py::array_t<std::uint32_t> target(static_cast<py::ssize_t>(graph.arc_count()));
             py::array_t<double> length(static_cast<py::ssize_t>(graph.arc_count()));
             for (ArcIndex a = 0; a < graph.arc_count(); ++a) {
               source.mutable_data()[a] = graph.arc(a).source;
               target.mutable_data()[a] = graph.arc(a).target;
               length.mutable_data()[a] = graph.arc(a).length;
             }
             return py::make_tuple(frozen(source), frozen(target), frozen(length));
           },
           "(source, target, length): numpy arrays over the arcs, sorted by (source, target)")
      .def("__repr__", [](const GraphView& g) {
        return "<hazsim.Graph: " + std::to_string(g.get().vertex_count()) + " vertices, " +
               std::to_string(g.get().arc_count()) + " arcs>";
      });
}

void bind_random(py::module_& module) {
  py::class_<RandomView>(module, "RandomStream",
                         "The planner's own random stream, keyed by (run, step): the same in every cell and on "
                         "any thread count")
      .def("uniform", [](const RandomView& r) { return r.get().uniform(); }, "uniform on [0, 1), 53 random bits")
      .def("below",
           [](const RandomView& r, std::uint64_t n) {
             if (n == 0) {
               throw py::value_error("below(n) needs n > 0");
             }
             return r.get().below(n);
           },
           "uniform on {0, …, n − 1}")
      .def("normal", [](const RandomView& r) { return r.get().normal(); }, "standard normal")
      .def("next_u64", [](const RandomView& r) { return r.get().next_u64(); }, "64 random bits");
}

// What the mission lets a planner simulate of its sensing (ObservationSimulator), or None when the
// caller gives none: the same object a C++ planner gets, valid as long as the query or start is.
py::object observations_view(const ObservationSimulator* simulator, std::shared_ptr<const Lease> lease,
                             py::object owner) {
  if (simulator == nullptr) {
    return py::none();
  }
  return make_view<ObservationsView>(*simulator, std::move(lease), std::move(owner));
}

std::uint32_t checked_image(const ObservationsView& o, std::uint32_t image) {
  if (image >= o.get().image_count()) {
    throw py::index_error("image " + std::to_string(image) + " is outside 0.." +
                          std::to_string(o.get().image_count() - 1));
  }
  return image;
}

int checked_level(int level) {
  if (level < 1 || level > kDangerLevels) {
    throw py::value_error("level must lie in 1..5");
  }
  return level;
}

py::list outcome_list(const std::vector<BeliefOutcome>& outcomes) {
  py::list list;
  for (const BeliefOutcome& outcome : outcomes) {
    list.append(py::make_tuple(pmf_array(outcome.belief), outcome.probability));
  }
  return list;
}

void bind_observations(py::module_& module) {
  py::class_<ObservationsView>(module, "Observations",
                               "What a planner may simulate of the team's sensing (the C++ ObservationSimulator): "
                               "which images a vertex may show, the danger an image deals, the belief the cell's "
                               "modality forms on observing it; never the images the run drew")
      .def_property_readonly("image_count", [](const ObservationsView& o) { return o.get().image_count(); })
      .def("pool", [](const ObservationsView& o, VertexIndex v) {
             const auto pool = o.get().pool(v);
             return py::tuple(py::cast(std::vector<std::uint32_t>(pool.begin(), pool.end())));
           }, py::arg("vertex"), "the images vertex may show: its segment's pool")
      .def("sample_image", [](const ObservationsView& o, VertexIndex v, const RandomView& r) {
             return o.get().sample_image(v, r.get());
           }, py::arg("vertex"), py::arg("random"), "an image for vertex as a run draws one")
      .def("sample_image_from_prior", [](const ObservationsView& o, const RandomView& r) {
             return o.get().sample_image_from_prior(r.get());
           }, py::arg("random"), "an image knowing only the prior")
      .def("sample_image_of_level", [](const ObservationsView& o, int level, const RandomView& r) {
             return o.get().sample_image_of_level(checked_level(level), r.get());
           }, py::arg("level"), py::arg("random"), "an image of that ground-truth level")
      .def("truth", [](const ObservationsView& o, std::uint32_t image) {
             return pmf_array(o.get().truth(checked_image(o, image)));
           }, py::arg("image"), "the image's true danger PMF")
      .def("sample_danger", [](const ObservationsView& o, std::uint32_t image, const RandomView& r) {
             return o.get().sample_danger(checked_image(o, image), r.get());
           }, py::arg("image"), py::arg("random"), "a danger level drawn as entering a vertex showing it draws one")
      .def("observe", [](const ObservationsView& o, std::uint32_t image, const RandomView& r) {
             return pmf_array(o.get().observe(checked_image(o, image), r.get()));
           }, py::arg("image"), py::arg("random"), "the belief the team would hold after observing it")
      .def("outcomes", [](const ObservationsView& o, std::uint32_t image) {
             return outcome_list(o.get().outcomes(checked_image(o, image)));
           }, py::arg("image"), "every belief observe() may give for the image, with its probability: [(belief, p)]")
      .def("belief_model_outcomes", [](const ObservationsView& o, int level) {
             return outcome_list(o.get().belief_model_outcomes(checked_level(level)));
           }, py::arg("level"), "the same in the team's belief model, for a vertex of that level");
}

void bind_start(py::module_& module) {
  py::class_<StartView>(module, "MissionStart", "What a planner is told when a mission starts (begin_mission)")
      .def_property_readonly("graph",
                             [](const StartView& s) { return graph_view(s.get().graph, s.lease, s.owner); })
      .def_property_readonly("start", [](const StartView& s) { return s.get().start; })
      .def_property_readonly("tau", [](const StartView& s) { return s.get().tau; })
      .def_property_readonly("exits", [](const StartView& s) { return vertex_tuple(s.get().exits); })
      .def_property_readonly("modality", [](const StartView& s) { return std::string(s.get().modality); })
      .def_property_readonly("run", [](const StartView& s) { return s.get().run; })
      .def_property_readonly("sensing_range", [](const StartView& s) { return s.get().sensing_range; })
      .def_property_readonly("prior", [](const StartView& s) { return pmf_array(s.get().prior); })
      .def_property_readonly("step_cap", [](const StartView& s) { return s.get().step_cap; })
      .def_property_readonly("speed", [](const StartView& s) { return s.get().speed; })
      .def_property_readonly("observations",
                             [](const StartView& s) { return observations_view(s.get().observations, s.lease, s.owner); },
                             "what the planner may simulate of the sensing (hazsim.Observations), or None");
}

void bind_query(py::module_& module) {
  py::class_<QueryView>(module, "Query", "What a planner may look at when it chooses the next vertex (next_vertex)")
      .def_property_readonly("graph",
                             [](const QueryView& q) { return graph_view(q.get().graph, q.lease, q.owner); })
      .def_property_readonly("current", [](const QueryView& q) { return q.get().current; }, "where the team is")
      .def_property_readonly("exits", [](const QueryView& q) { return vertex_tuple(q.get().exits); })
      .def_property_readonly("tau", [](const QueryView& q) { return q.get().tau; })
      .def_property_readonly("step", [](const QueryView& q) { return q.get().step; }, "arcs walked so far")
      .def_property_readonly("run", [](const QueryView& q) { return q.get().run; })
      .def_property_readonly("modality", [](const QueryView& q) { return std::string(q.get().modality); })
      .def_property_readonly("sensing_range", [](const QueryView& q) { return q.get().sensing_range; })
      .def_property_readonly("prior", [](const QueryView& q) { return pmf_array(q.get().prior); })
      .def_property_readonly("arcs_left", [](const QueryView& q) { return q.get().arcs_left; })
      .def_property_readonly("belief_revision", [](const QueryView& q) { return q.get().belief_revision; })
      .def_property_readonly("all_changed", [](const QueryView& q) { return q.get().all_changed; })
      .def_property_readonly("time", [](const QueryView& q) { return q.get().time; }, "seconds since the mission began")
      .def_property_readonly("speed", [](const QueryView& q) { return q.get().speed; })
      .def_property_readonly("closures_changed", [](const QueryView& q) { return q.get().closures_changed; },
                             "a closure became known since the previous query")
      .def_property_readonly(
          "observed_at",
          [](const QueryView& q) {
            return cached<QueryView>(q.observed_at, q,
                                     [](const QueryView& v) { return py::object(frozen_copy(v.get().observed_at)); });
          },
          "when the team last observed each vertex (-inf: never): a read-only float64 array")
      .def_property_readonly(
          "closed",
          [](const QueryView& q) {
            return cached<QueryView>(q.closed, q, [](const QueryView& v) { return observed_array(v.get().closed); });
          },
          "whether the team knows each vertex is closed: a read-only bool array (empty when nothing can close); "
          "choosing one is an error")
      .def_property_readonly(
          "closed_arcs",
          [](const QueryView& q) {
            return cached<QueryView>(q.closed_arcs, q,
                                     [](const QueryView& v) { return observed_array(v.get().closed_arcs); });
          },
          "whether the team knows each arc's link is closed, by arc index: a read-only bool array (empty when "
          "nothing can close)")
      .def_property_readonly(
          "beliefs",
          [](const QueryView& q) {
            return cached<QueryView>(q.beliefs, q, [](const QueryView& v) { return beliefs_array(v.get().beliefs); });
          },
          "b_j for every vertex: a read-only V × 5 float64 array (row j: P(d_j = 1..5))")
      .def_property_readonly(
          "survival",
          [](const QueryView& q) {
            return cached<QueryView>(q.survival, q,
                                     [](const QueryView& v) { return survival_array(v.get().survival); });
          },
          "ŝ_j = P(d_j ≤ τ) for every vertex: a read-only float64 array")
      .def_property_readonly(
          "observed",
          [](const QueryView& q) {
            return cached<QueryView>(q.observed, q,
                                     [](const QueryView& v) { return observed_array(v.get().observed); });
          },
          "whether the team has observed each vertex: a read-only bool array")
      .def_property_readonly(
          "changed",
          [](const QueryView& q) {
            return cached<QueryView>(q.changed, q,
                                     [](const QueryView& v) { return py::object(frozen_copy(v.get().changed)); });
          },
          "the vertices whose ŝ changed since the previous query (meaningful when not all_changed)")
      .def_property_readonly("random",
                             [](const QueryView& q) { return make_view<RandomView>(q.get().random, q.lease, q.owner); })
      .def_property_readonly("observations",
                             [](const QueryView& q) { return observations_view(q.get().observations, q.lease, q.owner); },
                             "what the planner may simulate of the sensing (hazsim.Observations), or None")
      .def("__repr__", [](const QueryView& q) {
        const PlanningQuery& query = q.get();
        return "<hazsim.Query: vertex " + std::to_string(query.current) + ", step " + std::to_string(query.step) +
               ", τ=" + std::to_string(query.tau) + ">";
      });
}

} // namespace

py::object beliefs_array(std::span<const DangerPmf> beliefs) {
  py::array_t<double> array({static_cast<py::ssize_t>(beliefs.size()), static_cast<py::ssize_t>(kDangerLevels)});
  if (!beliefs.empty()) {
    std::memcpy(array.mutable_data(), beliefs.data(), beliefs.size() * sizeof(DangerPmf));
  }
  return frozen(array);
}

py::object survival_array(std::span<const double> survival) { return frozen_copy(survival); }

std::vector<VertexIndex> sorted_neighbours(const Graph& graph, VertexIndex v, bool out) {
  std::vector<VertexIndex> result;
  for (ArcIndex a : out ? graph.out_arcs(v) : graph.in_arcs(v)) {
    result.push_back(out ? graph.arc(a).target : graph.arc(a).source);
  }
  std::sort(result.begin(), result.end()); // the arcs' own order already; sorted to promise it
  return result;
}

py::object observed_array(std::span<const std::uint8_t> observed) {
  py::array_t<bool> array(static_cast<py::ssize_t>(observed.size()));
  std::transform(observed.begin(), observed.end(), array.mutable_data(), [](std::uint8_t o) { return o != 0; });
  return frozen(array);
}

py::object graph_view(const Graph& graph, std::shared_ptr<const Lease> lease, py::object owner) {
  return make_view<GraphView>(graph, std::move(lease), std::move(owner));
}

py::object start_view(const MissionStart& start, std::shared_ptr<const Lease> lease, py::object owner) {
  return make_view<StartView>(start, std::move(lease), std::move(owner));
}

py::object query_view(const PlanningQuery& query, std::shared_ptr<const Lease> lease, py::object owner) {
  return make_view<QueryView>(query, std::move(lease), std::move(owner));
}

const MissionStart& start_of(py::handle view) {
  if (!py::isinstance<StartView>(view)) {
    throw py::type_error("expected a hazsim.MissionStart, got " + std::string(py::str(view.get_type())));
  }
  return view.cast<const StartView&>().get();
}

const PlanningQuery& query_of(py::handle view) {
  if (!py::isinstance<QueryView>(view)) {
    throw py::type_error("expected a hazsim.Query, got " + std::string(py::str(view.get_type())));
  }
  return view.cast<const QueryView&>().get();
}

void bind_views(py::module_& module) {
  bind_graph(module);
  bind_random(module);
  bind_observations(module);
  bind_start(module);
  bind_query(module);
}

} // namespace hazsim::python
