#include "hazsim/engine/mission.hpp"

#include "hazsim/engine/mission_observation_simulator.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/experiment.hpp"

#include "hazsim/fusion/fusion.hpp"
#include "hazsim/core/rng.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hazsim {

std::string_view mission_end_name(MissionEnd end) {
  switch (end) {
  case MissionEnd::exit: return "exit";
  case MissionEnd::hazard: return "hazard";
  case MissionEnd::step_cap: return "step-cap";
  case MissionEnd::stranded: return "stranded";
  }
  return "?";
}

namespace {

std::string pmf_text(const DangerPmf& pmf) {
  return fmt::format("[{:.3f} {:.3f} {:.3f} {:.3f} {:.3f}]", pmf[0], pmf[1], pmf[2], pmf[3], pmf[4]);
}

// The state of one mission while its events are processed.
class MissionRun {
public:
  MissionRun(const Experiment& experiment, std::size_t cell, const World& world, Planner& planner,
             MissionWorkspace& workspace, std::vector<TraceEntry>* trace, std::span<double> metrics)
      : experiment_(experiment), graph_(experiment.graph()), model_(experiment.observations()),
        cell_(experiment.cells()[cell]), spec_(experiment.scenario().planners[cell_.planner]), world_(world),
        planner_(planner), work_(workspace), trace_(trace), metrics_(metrics), modality_name_(cell_.modality.name()),
        simulator_(experiment, cell_.modality) {
    if (!metrics_.empty() && metrics_.size() != spec_.metrics.size()) {
      throw std::logic_error(fmt::format("simulate_mission: {} metric values for the {} metrics of planner '{}'",
                                         metrics_.size(), spec_.metrics.size(), spec_.label));
    }
  }

  MissionRecord run() {
    initialise_beliefs();
    work_.events.clear();
    record_.final_vertex = world_.start;
    current_ = world_.start;
    const Scenario& scenario = experiment_.scenario();
    const MissionStart start{graph_,         world_.start,          cell_.tau,
                             graph_.exits(), modality_name_,        world_.run,
                             scenario.sensing_range, model_.fusion().prior, scenario.step_cap,
                             &simulator_};
    guarded("begin_mission", [&] { planner_.begin_mission(start); });
    work_.events.schedule(0.0, graph_.is_exit(world_.start) ? EventKind::exit : EventKind::observe, world_.start);
    while (!finished_) {
      handle(work_.events.next());
    }
    return record_;
  }

private:
  void initialise_beliefs() {
    const std::size_t n = graph_.vertex_count();
    work_.belief.resize(n);
    work_.survival.resize(n);
    work_.observed.assign(n, cell_.modality.knows_map() ? 1 : 0);
    work_.visits.assign(n, 0);
    work_.changed.clear();
    if (cell_.modality.knows_map()) {
      for (VertexIndex v = 0; v < n; ++v) {
        set_belief(v, model_.initial_belief(cell_.modality, world_.image[v]));
      }
    } else {
      const DangerPmf prior = model_.initial_belief(cell_.modality, 0);
      const double prior_survival = survival_probability(prior, cell_.tau);
      std::fill(work_.belief.begin(), work_.belief.end(), prior);
      std::fill(work_.survival.begin(), work_.survival.end(), prior_survival);
    }
  }

  // Runs a call into the planner: any exception from the planner's own code becomes a PlannerError
  // naming the planner, the run, the step and where the team was, so a bug in a plug-in is
  // reported as the plug-in's, not as an internal error of hazsim.
  template <class Call> void guarded(std::string_view what, Call&& call) {
    try {
      call();
    } catch (const PlannerError&) {
      throw;
    } catch (const std::exception& error) {
      throw PlannerError(fmt::format("planner '{}' ({}) failed in {} at run {}, step {} (vertex '{}', {}, τ={}): {}",
                                     spec_.label, spec_.name, what, world_.run, record_.steps,
                                     graph_.vertex(current_).id, cell_.modality.name(), cell_.tau, error.what()));
    }
  }

  void set_belief(VertexIndex v, const DangerPmf& belief) {
    work_.belief[v] = belief;
    work_.survival[v] = survival_probability(belief, cell_.tau);
  }

  void log(const Event& event, std::string detail) {
    if (trace_) {
      trace_->push_back(TraceEntry{event, std::move(detail), std::nullopt});
    }
  }

  // A planner call with the beliefs it was given. They are copied because the team's later
  // observations overwrite them in place.
  void log_decision(const Event& event, std::string detail, VertexIndex chosen, const PlanningQuery& query) {
    if (!trace_) {
      return;
    }
    std::optional<DecisionExplanation> explanation;
    guarded("explain", [&] { explanation = planner_.explain(query); });
    if (explanation) {
      detail += describe_candidates(*explanation);
    }
    trace_->push_back(TraceEntry{event, std::move(detail),
                                 TraceDecision{record_.steps, chosen, work_.survival, work_.observed, explanation}});
  }

  // "\n      candidates: a w=… to-exit=…/4 arcs via 1; … → a (tie settled by arcs)" for the text trace.
  std::string describe_candidates(const DecisionExplanation& explanation) const {
    std::string text = "\n      candidates:";
    for (const DecisionCandidate& c : explanation.candidates) {
      text += fmt::format(" {} w={:.6g} to-exit={:.6g}/{} arcs via {};", graph_.vertex(c.vertex).id, c.entry_weight,
                          c.cost_to_exit, c.arcs, graph_.vertex(c.exit).id);
    }
    if (explanation.chosen == kNoVertex) {
      return text + " none reaches an exit";
    }
    return text + fmt::format(" → {} ({})", graph_.vertex(explanation.chosen).id,
                              explanation.tie ? "a tie, settled by " + explanation.settled_by
                                              : "the cheapest");
  }

  void finish(const Event& event, MissionEnd end) {
    record_.end = end;
    record_.time = event.time;
    record_.final_vertex = event.vertex;
    finished_ = true;
    log(event, std::string(mission_end_name(end)));
    guarded("end_mission", [&] { planner_.end_mission(MissionOutcome{end, record_.steps, record_.final_vertex}); });
    if (!metrics_.empty()) {
      report_metrics();
    }
  }

  void report_metrics() {
    std::fill(metrics_.begin(), metrics_.end(), 0.0);
    guarded("report_metrics", [&] { planner_.report_metrics(metrics_); });
    for (std::size_t k = 0; k < metrics_.size(); ++k) {
      if (!std::isfinite(metrics_[k])) {
        throw PlannerError(fmt::format("planner '{}' ({}) reported metric '{}' = {} at run {} ({}, τ={}): metrics "
                                       "must be finite",
                                       spec_.label, spec_.name, spec_.metrics[k].name, metrics_[k], world_.run,
                                       cell_.modality.name(), cell_.tau));
      }
    }
  }

  void handle(const Event& event) {
    switch (event.kind) {
    case EventKind::observe: observe(event); break;
    case EventKind::replan: replan(event); break;
    case EventKind::depart: depart(event); break;
    case EventKind::arrive: arrive(event); break;
    case EventKind::survival_check: check_survival(event); break;
    case EventKind::exit: finish(event, MissionEnd::exit); break;
    case EventKind::death: finish(event, MissionEnd::hazard); break;
    case EventKind::step_cap: finish(event, MissionEnd::step_cap); break;
    case EventKind::stranded: finish(event, MissionEnd::stranded); break;
    }
  }

  void observe(const Event& event) {
    std::string detail;
    if (experiment_.scenario().sensing_range == 1) { // the paper's range: the out-neighbours, no search
      for (ArcIndex a : graph_.out_arcs(event.vertex)) {
        observe_vertex(graph_.arc(a).target, detail);
      }
    } else {
      for (VertexIndex w : within_range(event.vertex)) {
        observe_vertex(w, detail);
      }
    }
    log(event, detail.empty() ? "nothing new" : detail);
    work_.events.schedule(event.time, EventKind::replan, event.vertex);
  }

  // The vertices within the sensing range of `from` along arcs, nearest first (ties: as the
  // breadth-first search meets them, out-arcs in increasing target order), `from` excluded.
  const std::vector<VertexIndex>& within_range(VertexIndex from) {
    const std::uint32_t range = experiment_.scenario().sensing_range;
    work_.hops.assign(graph_.vertex_count(), std::numeric_limits<std::uint32_t>::max());
    work_.in_range.clear();
    work_.hops[from] = 0;
    std::size_t head = 0;
    VertexIndex v = from;
    while (true) {
      if (work_.hops[v] < range) {
        for (ArcIndex a : graph_.out_arcs(v)) {
          const VertexIndex w = graph_.arc(a).target;
          if (work_.hops[w] == std::numeric_limits<std::uint32_t>::max()) {
            work_.hops[w] = work_.hops[v] + 1;
            work_.in_range.push_back(w);
          }
        }
      }
      if (head == work_.in_range.size()) {
        return work_.in_range;
      }
      v = work_.in_range[head++];
    }
  }

  void observe_vertex(VertexIndex w, std::string& detail) {
    if (work_.observed[w]) {
      return;
    }
    work_.observed[w] = 1;
    const bool senses = cell_.modality.kind != ModalityKind::no_sensor && !cell_.modality.knows_map();
    if (!senses) {
      return;
    }
    // The words said about w are the same in every cell of this run.
    RandomStream words(experiment_.scenario().seed, RandomPurpose::word_sampling, world_.run, w);
    ObservationDetail observation;
    const double survival_before = work_.survival[w];
    set_belief(w, model_.observe(cell_.modality, world_.image[w], words, work_.word_scratch,
                                 trace_ ? &observation : nullptr));
    ++belief_revision_;
    if (work_.survival[w] != survival_before) { // each vertex is observed once, so listed once
      work_.changed.push_back(w);
    }
    if (trace_) {
      detail += describe_observation(w, observation);
    }
  }

  std::string describe_observation(VertexIndex w, const ObservationDetail& observation) const {
    std::string words;
    const auto& keywords = experiment_.inputs().dataset->keywords();
    for (const auto& [keyword, estimate] : observation.words) {
      words += fmt::format("{}{}→{}", words.empty() ? "" : " ", keywords[keyword].text, estimate);
    }
    std::string text = fmt::format("\n      {}:", graph_.vertex(w).id);
    if (observation.vision) {
      text += fmt::format(" y_V={}", observation.vision);
    }
    if (!words.empty()) {
      text += " words=[" + words + "]";
    }
    return text + fmt::format(" belief={} ŝ={:.4f}", pmf_text(work_.belief[w]), work_.survival[w]);
  }

  void replan(const Event& event) {
    if (record_.steps >= experiment_.scenario().step_cap) {
      work_.events.schedule(event.time, EventKind::step_cap, event.vertex);
      log(event, "step cap reached");
      return;
    }
    RandomStream random(experiment_.scenario().seed, RandomPurpose::planner, world_.run, record_.steps);
    // The changes since the last query are handed over; new ones collect from here on.
    std::swap(work_.changed, work_.queried_changed);
    work_.changed.clear();
    const Scenario& scenario = experiment_.scenario();
    const PlanningQuery query{graph_,
                              event.vertex,
                              work_.belief,
                              work_.survival,
                              belief_revision_,
                              cell_.tau,
                              graph_.exits(),
                              record_.steps,
                              random,
                              work_.queried_changed,
                              !queried_,
                              work_.observed,
                              modality_name_,
                              world_.run,
                              scenario.sensing_range,
                              model_.fusion().prior,
                              scenario.step_cap - record_.steps,
                              &simulator_};
    queried_ = true;
    VertexIndex next = kNoVertex;
    guarded("next_vertex", [&] { next = planner_.next_vertex(query); });
    ++record_.replans;
    if (next == kNoVertex) {
      log_decision(event, "no way to an exit", next, query);
      work_.events.schedule(event.time, EventKind::stranded, event.vertex);
      return;
    }
    const auto arc = next < graph_.vertex_count() ? graph_.find_arc(event.vertex, next) : std::nullopt;
    if (!arc) {
      throw PlannerError(fmt::format("planner '{}' ({}) returned {}, which is not a neighbour of vertex '{}' "
                                     "(run {}, step {}, {})",
                                     spec_.label, spec_.name,
                                     next < graph_.vertex_count() ? "vertex '" + graph_.vertex(next).id + "'"
                                                                  : fmt::format("index {}", next),
                                     graph_.vertex(event.vertex).id, world_.run, record_.steps,
                                     cell_.modality.name()));
    }
    log_decision(event, trace_ ? fmt::format("next {} (ŝ={:.4f})", graph_.vertex(next).id, work_.survival[next]) : "",
                 next, query);
    work_.events.schedule(event.time, EventKind::depart, event.vertex, *arc);
  }

  void depart(const Event& event) {
    const Arc& arc = graph_.arc(event.arc);
    ++record_.steps;
    log(event, trace_ ? fmt::format("→ {} ({:.2f} {})", graph_.vertex(arc.target).id, arc.length,
                                    length_unit(experiment_.scenario()))
                      : "");
    work_.events.schedule(event.time + arc.length / experiment_.scenario().speed, EventKind::arrive, arc.target,
                          event.arc);
  }

  void arrive(const Event& event) {
    record_.path_length += graph_.arc(event.arc).length;
    current_ = event.vertex;
    log(event, "");
    work_.events.schedule(event.time, EventKind::survival_check, event.vertex);
  }

  void check_survival(const Event& event) {
    const std::uint32_t visit = work_.visits[event.vertex]++;
    const int danger = danger_on_entry(experiment_, world_, event.vertex, visit);
    const bool survives = danger <= cell_.tau;
    if (trace_) {
      const PoolImage& image = model_.image(world_.image[event.vertex]);
      log(event, fmt::format("D={} {} τ={} (visit {}, image {}, p={})", danger, survives ? "≤" : ">", cell_.tau,
                             visit, experiment_.inputs().dataset->images()[image.dataset_index].img_path,
                             pmf_text(image.truth)));
    }
    const EventKind next = !survives ? EventKind::death
                           : graph_.is_exit(event.vertex) ? EventKind::exit
                                                          : EventKind::observe;
    work_.events.schedule(event.time, next, event.vertex);
  }

  const Experiment& experiment_;
  const Graph& graph_;
  const ObservationModel& model_;
  const Cell& cell_;
  const PlannerSpec& spec_;
  const World& world_;
  Planner& planner_;
  MissionWorkspace& work_;
  std::vector<TraceEntry>* trace_;
  std::span<double> metrics_; // empty: not asked for
  const std::string modality_name_; // what the planner's queries point to
  const MissionObservationSimulator simulator_;
  MissionRecord record_;
  VertexIndex current_ = 0;
  std::uint64_t belief_revision_ = 0;
  bool queried_ = false; // the planner has been asked once in this mission
  bool finished_ = false;
};

} // namespace

MissionRecord simulate_mission(const Experiment& experiment, std::size_t cell, const World& world, Planner& planner,
                               MissionWorkspace& workspace, std::vector<TraceEntry>* trace, std::span<double> metrics) {
  return MissionRun(experiment, cell, world, planner, workspace, trace, metrics).run();
}

std::unique_ptr<Planner> make_planner(const PlannerRegistry& registry, const PlannerSpec& spec) {
  try {
    return registry.create(spec.name, spec.parameters);
  } catch (const std::exception& error) {
    throw PlannerError(fmt::format("planner '{}' ({}) could not be made: {}", spec.label, spec.name, error.what()));
  }
}

MissionRecord replay_mission(const Experiment& experiment, const PlannerRegistry& registry, std::size_t cell,
                             std::uint64_t run, std::vector<TraceEntry>* trace, std::vector<double>* metrics) {
  const PlannerSpec& spec = experiment.scenario().planners[experiment.cells()[cell].planner];
  const std::unique_ptr<Planner> planner = make_planner(registry, spec);
  World world;
  sample_world(experiment, run, world);
  MissionWorkspace workspace;
  if (metrics) {
    metrics->assign(spec.metrics.size(), 0.0);
  }
  return simulate_mission(experiment, cell, world, *planner, workspace, trace,
                          metrics ? std::span<double>(*metrics) : std::span<double>());
}

std::string format_trace(const Experiment& experiment, const std::vector<TraceEntry>& trace) {
  std::string text;
  for (const TraceEntry& entry : trace) {
    const Event& event = entry.event;
    text += fmt::format("t={:9.3f}  #{:<4} {:<9} {:<6} {}\n", event.time, event.sequence, event_name(event.kind),
                        experiment.graph().vertex(event.vertex).id, entry.detail);
  }
  return text;
}

} // namespace hazsim
