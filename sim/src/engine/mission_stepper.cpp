#include "hazsim/engine/mission_stepper.hpp"

#include "hazsim/engine/world.hpp"
#include "hazsim/fusion/fusion.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <limits>

namespace hazsim {
namespace {

std::string pmf_text(const DangerPmf& pmf) {
  return fmt::format("[{:.3f} {:.3f} {:.3f} {:.3f} {:.3f}]", pmf[0], pmf[1], pmf[2], pmf[3], pmf[4]);
}

MissionStart mission_start(const Experiment& experiment, const Cell& cell, const World& world,
                           std::string_view modality_name, const ObservationSimulator& simulator,
                           const std::optional<KnownHazard>& known_hazard) {
  const Scenario& scenario = experiment.scenario();
  const Graph& graph = experiment.graph();
  return MissionStart{graph,         world.start,          cell.tau,
                      graph.exits(), modality_name,        world.run,
                      scenario.sensing_range, experiment.observations().fusion().prior, scenario.step_cap,
                      &simulator,    scenario.speed,       known_hazard ? &*known_hazard : nullptr,
                      scenario.world == WorldModel::static_world};
}

// The model is told only when the scenario says so, and only when there is a model to tell.
std::optional<KnownHazard> known_hazard(const Scenario& scenario) {
  if (!scenario.hazard.known || scenario.hazard.is_static()) {
    return std::nullopt;
  }
  return KnownHazard{scenario.hazard, scenario.segment_of_vertex};
}

// The oracle knows the run's future, when it has one.
std::optional<MissionTrajectory> oracle_trajectory(const Experiment& experiment, const Cell& cell, const World& world) {
  if (cell.modality.kind != ModalityKind::oracle || experiment.scenario().hazard.is_frozen()) {
    return std::nullopt;
  }
  return std::optional<MissionTrajectory>(std::in_place, experiment, world, cell.tau);
}

} // namespace

MissionStepper::MissionStepper(const Experiment& experiment, std::size_t cell, const World& world,
                               MissionWorkspace& workspace, std::vector<TraceEntry>* trace)
    : experiment_(experiment), graph_(experiment.graph()), model_(experiment.observations()),
      cell_(experiment.cells()[cell]), spec_(experiment.scenario().planners[cell_.planner]), world_(world),
      dynamic_hazard_(!experiment.scenario().hazard.is_static()), work_(workspace), trace_(trace),
      modality_name_(cell_.modality.name()), simulator_(experiment, cell_.modality),
      known_hazard_(known_hazard(experiment.scenario())), trajectory_(oracle_trajectory(experiment, cell_, world)),
      start_(mission_start(experiment, cell_, world, modality_name_, simulator_, known_hazard_)),
      closures_(experiment, world, workspace, cell_.modality.knows_map()) {
  initialise_beliefs();
  work_.events.clear();
  record_.final_vertex = world_.start;
  current_ = world_.start;
  work_.events.schedule(0.0, graph_.is_exit(world_.start) ? EventKind::exit : EventKind::observe, world_.start);
  if (dynamic_hazard_) {
    const std::size_t n = graph_.vertex_count();
    const std::span<const std::uint32_t> images = world_.images();
    work_.image.assign(images.begin(), images.end());
    work_.version.assign(n, 0);
    work_.seen_version.assign(n, 0);
    work_.listed.assign(n, 0);
    if (world_.hazard.groups() > 0) { // one hazard event is due at a time; each schedules the next
      work_.events.schedule_hazard(world_.hazard.group_time(0), 0);
    }
  }
  if (!world_.hazard.closures.empty()) { // likewise one closure at a time
    work_.events.schedule_closure(world_.hazard.closures.front().time, 0);
  }
}

std::string MissionStepper::planner_description() const {
  return fmt::format("planner '{}' ({})", spec_.label, spec_.name);
}

const PlanningQuery* MissionStepper::next_decision() {
  while (!finished_ && !pending_query_) {
    handle(work_.events.next());
  }
  return pending_query_ ? &*pending_query_ : nullptr;
}

void MissionStepper::initialise_beliefs() {
  const std::size_t n = graph_.vertex_count();
  work_.changed.clear();
  if (cell_.modality.knows_map()) {
    start_survival_ = std::numeric_limits<double>::quiet_NaN(); // each vertex's own
    work_.untouched.valid = false;
    work_.belief.resize(n);
    work_.survival.resize(n);
    work_.observed.assign(n, 1);
    work_.observed_at.assign(n, 0.0);
    work_.visits.assign(n, 0);
    for (VertexIndex v = 0; v < n; ++v) {
      set_belief(v, model_.initial_belief(cell_.modality, world_.image(v)));
    }
  } else {
    const DangerPmf prior = model_.initial_belief(cell_.modality, 0);
    const double prior_survival = survival_probability(prior, cell_.tau);
    start_survival_ = prior_survival;
    MissionWorkspace::Untouched& untouched = work_.untouched;
    if (untouched.valid && untouched.vertices == n && untouched.belief == prior && untouched.survival == prior_survival) {
      for (const VertexIndex v : work_.touched) { // the rest already holds the start's values
        work_.belief[v] = prior;
        work_.survival[v] = prior_survival;
        work_.observed[v] = 0;
        work_.observed_at[v] = kNeverObserved;
        work_.visits[v] = 0;
      }
    } else {
      work_.belief.assign(n, prior);
      work_.survival.assign(n, prior_survival);
      work_.observed.assign(n, 0);
      work_.observed_at.assign(n, kNeverObserved);
      work_.visits.assign(n, 0);
      untouched = {true, n, prior, prior_survival};
    }
  }
  work_.touched.clear();
}

void MissionStepper::set_belief(VertexIndex v, const DangerPmf& belief) {
  work_.touched.push_back(v);
  work_.belief[v] = belief;
  work_.survival[v] = survival_probability(belief, cell_.tau);
}

TraceEntry* MissionStepper::log(const Event& event, std::string detail) {
  if (!trace_) {
    return nullptr;
  }
  TraceEntry& entry = trace_->emplace_back();
  entry.event = event;
  entry.detail = std::move(detail);
  return &entry;
}

// "\n      candidates: a w=… to-exit=…/4 arcs via 1; … → a (tie settled by arcs)" for the text trace.
std::string MissionStepper::describe_candidates(const DecisionExplanation& explanation) const {
  std::string text = "\n      candidates:";
  for (const DecisionCandidate& c : explanation.candidates) {
    if (c.value) { // an exact value, not a path
      text += fmt::format(" {} value={:.6g} (w={:.6g});", graph_.vertex(c.vertex).id, *c.value, c.entry_weight);
      continue;
    }
    text += fmt::format(" {} w={:.6g} to-exit={:.6g}/{} arcs via {};", graph_.vertex(c.vertex).id, c.entry_weight,
                        c.cost_to_exit, c.arcs, c.exit == kNoVertex ? std::string("—") : graph_.vertex(c.exit).id);
  }
  if (explanation.chosen == kNoVertex) {
    return text + " none reaches an exit";
  }
  return text + fmt::format(" → {} ({})", graph_.vertex(explanation.chosen).id,
                            explanation.tie ? "a tie, settled by " + explanation.settled_by
                                              : explanation.settled_by == "value" ? "the best value" : "the cheapest");
}

void MissionStepper::check_explanation(const DecisionExplanation& explanation) const {
  // A plug-in's or a Python planner's explanation names vertices by index: each must be one.
  const auto check = [&](VertexIndex v, bool may_be_none, const char* what) {
    if (v >= graph_.vertex_count() && !(may_be_none && v == kNoVertex)) {
      throw PlannerError(fmt::format("{} explained its decision with {} index {}, which is not a vertex (run {}, step {})",
                                     planner_description(), what, v, world_.run, record_.steps));
    }
  };
  for (const DecisionCandidate& candidate : explanation.candidates) {
    check(candidate.vertex, false, "candidate");
    check(candidate.exit, true, "exit");
  }
  check(explanation.chosen, true, "chosen vertex");
}

void MissionStepper::finish(const Event& event, MissionEnd end) {
  record_.end = end;
  record_.time = event.time;
  record_.final_vertex = event.vertex;
  finished_ = true;
  log(event, std::string(mission_end_name(end)));
}

void MissionStepper::handle(const Event& event) {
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
  case EventKind::hazard: change_hazard(event); break;
  case EventKind::closure: apply_closure(event); break;
  case EventKind::trapped: finish(event, MissionEnd::trapped); break;
  }
}

void MissionStepper::observe(const Event& event) {
  last_observed_.clear();
  closures_.forget_recent();
  closures_.observe_links_at(event.vertex);
  if (experiment_.scenario().sensing_range == 1) { // the paper's range: the out-neighbours, no search
    for (ArcIndex a : graph_.out_arcs(event.vertex)) {
      sense(graph_.arc(a).target, event.time);
    }
  } else {
    for (VertexIndex w : within_range(event.vertex)) {
      sense(w, event.time);
    }
  }
  if (trace_) {
    const std::string closed = closures_.recent_text();
    std::string detail;
    if (senses()) { // without a sensor the text names no vertex: nothing was sensed
      for (const TraceObservation& observation : observations_) {
        detail += describe_observation(observation);
      }
    }
    if (!closed.empty()) { // seen without a sensor too: a shut door needs none
      detail += "\n      sees closed: " + closed;
    }
    log(event, detail.empty() ? "nothing new" : detail)->observations = std::move(observations_);
    observations_.clear(); // moved from: valid but unspecified, and reused at the next arrival
  }
  work_.events.schedule(event.time, EventKind::replan, event.vertex);
}

// The vertices within the sensing range of `from` along arcs, nearest first (ties: as the
// breadth-first search meets them, out-arcs in increasing target order), `from` excluded.
const std::vector<VertexIndex>& MissionStepper::within_range(VertexIndex from) {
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

void MissionStepper::sense(VertexIndex w, double time) {
  closures_.observe_vertex(w);
  work_.touched.push_back(w);
  work_.observed_at[w] = time; // unchanged since it was last observed, or observed again below
  observe_vertex(w);
}

bool MissionStepper::senses() const {
  return cell_.modality.kind != ModalityKind::no_sensor && !cell_.modality.knows_map();
}

void MissionStepper::observe_vertex(VertexIndex w) {
  // Observing a vertex that has not changed since the team last observed it would give the same
  // image and the same words again, hence the same belief: it is skipped. Under the static hazard a
  // vertex never changes, so each is observed once.
  if (work_.observed[w] && (!dynamic_hazard_ || work_.seen_version[w] == work_.version[w])) {
    return;
  }
  work_.observed[w] = 1;
  const std::uint32_t version = dynamic_hazard_ ? work_.version[w] : 0;
  if (dynamic_hazard_) {
    work_.seen_version[w] = version;
  }
  last_observed_.push_back(w);
  ObservationDetail observation;
  if (senses()) {
    // The words said about w's image are the same in every cell of this run.
    const double survival_before = work_.survival[w];
    ObservationDetail* detail = trace_ ? &observation : nullptr;
    if (version == 0) { // the run's words about its start image, drawn once for every cell (World::words_said)
      const std::span<const std::uint32_t> said =
          cell_.modality.uses_language()
              ? world_.words_said(w, static_cast<std::uint32_t>(cell_.modality.words))
              : std::span<const std::uint32_t>();
      set_belief(w, model_.observe(cell_.modality, shown(w), said, detail));
    } else {
      RandomStream words(experiment_.scenario().seed, RandomPurpose::hazard_words, world_.run, w, version);
      set_belief(w, model_.observe(cell_.modality, shown(w), words, work_.word_scratch, detail));
    }
    ++belief_revision_;
    if (work_.survival[w] != survival_before) {
      note_changed(w);
    }
  }
  if (trace_) { // a vertex observed without a sensor is listed too: its flag turns 1, its belief stays
    observations_.push_back(TraceObservation{w, std::move(observation), work_.belief[w], work_.survival[w]});
  }
}

std::string MissionStepper::describe_observation(const TraceObservation& observation) const {
  std::string words;
  const auto& keywords = experiment_.inputs().dataset->keywords();
  for (const auto& [keyword, estimate] : observation.sensed.words) {
    words += fmt::format("{}{}→{}", words.empty() ? "" : " ", keywords[keyword].text, estimate);
  }
  std::string text = fmt::format("\n      {}:", graph_.vertex(observation.vertex).id);
  if (observation.sensed.vision) {
    text += fmt::format(" y_V={}", observation.sensed.vision);
  }
  if (!words.empty()) {
    text += " words=[" + words + "]";
  }
  return text + fmt::format(" belief={} ŝ={:.4f}", pmf_text(observation.belief), observation.survival);
}

void MissionStepper::replan(const Event& event) {
  const Scenario& scenario = experiment_.scenario();
  if (!closures_.exit_reachable_from(event.vertex)) {
    work_.events.schedule(event.time, EventKind::trapped, event.vertex);
    log(event, "every way to an exit has closed");
    return;
  }
  if (record_.steps >= scenario.step_cap) {
    work_.events.schedule(event.time, EventKind::step_cap, event.vertex);
    log(event, "step cap reached");
    return;
  }
  pending_random_.emplace(scenario.seed, RandomPurpose::planner, world_.run, record_.steps);
  // The changes since the last query are handed over; new ones collect from here on.
  std::swap(work_.changed, work_.queried_changed);
  work_.changed.clear();
  if (dynamic_hazard_) {
    for (const VertexIndex v : work_.queried_changed) {
      work_.listed[v] = 0;
    }
  }
  pending_event_ = event;
  pending_query_.emplace(PlanningQuery{graph_,
                                       event.vertex,
                                       work_.belief,
                                       work_.survival,
                                       belief_revision_,
                                       cell_.tau,
                                       graph_.exits(),
                                       record_.steps,
                                       *pending_random_,
                                       work_.queried_changed,
                                       !queried_,
                                       work_.observed,
                                       modality_name_,
                                       world_.run,
                                       scenario.sensing_range,
                                       model_.fusion().prior,
                                       scenario.step_cap - record_.steps,
                                       &simulator_});
  PlanningQuery& query = *pending_query_;
  query.time = event.time;
  query.speed = scenario.speed;
  query.observed_at = work_.observed_at;
  query.closed = closures_.known_vertices();
  query.closed_arcs = closures_.known_arcs();
  query.closures_changed = closures_.take_learnt() && queried_;
  query.all_changed = query.all_changed || query.closures_changed; // a planner must look at every way again
  query.hazard = start_.hazard;
  query.trajectory = trajectory_ ? &*trajectory_ : nullptr;
  query.start_survival = start_survival_;
  query.set_since_start = work_.touched;
  queried_ = true;
}

void MissionStepper::choose(VertexIndex next, std::optional<DecisionExplanation> explanation) {
  if (!pending_query_) {
    throw std::logic_error("MissionStepper::choose without a pending decision");
  }
  const Event event = *pending_event_;
  ++record_.replans;
  std::optional<ArcIndex> arc;
  if (next != kNoVertex) {
    arc = next < graph_.vertex_count() ? graph_.find_arc(event.vertex, next) : std::nullopt;
    if (!arc) {
      throw PlannerError(fmt::format("{} returned {}, which is not a neighbour of vertex '{}' (run {}, step {}, {})",
                                     planner_description(),
                                     next < graph_.vertex_count() ? "vertex '" + graph_.vertex(next).id + "'"
                                                                  : fmt::format("index {}", next),
                                     graph_.vertex(event.vertex).id, world_.run, record_.steps,
                                     cell_.modality.name()));
    }
    if (closures_.knows_vertex_closed(next) || closures_.knows_arc_closed(*arc)) {
      throw PlannerError(fmt::format("{} returned vertex '{}', which the team knows is closed{} (run {}, step {}, {})",
                                     planner_description(), graph_.vertex(next).id,
                                     closures_.knows_vertex_closed(next) ? "" : " (its link from the current vertex)",
                                     world_.run, record_.steps, cell_.modality.name()));
    }
  }
  if (explanation) {
    check_explanation(*explanation);
  }
  if (trace_) {
    // The beliefs are copied because the team's later observations overwrite them in place.
    std::string detail = next == kNoVertex ? "no way to an exit"
                                           : fmt::format("next {} (ŝ={:.4f})", graph_.vertex(next).id,
                                                         work_.survival[next]);
    if (explanation) {
      detail += describe_candidates(*explanation);
    }
    log(event, std::move(detail))->decision =
        TraceDecision{record_.steps, next, work_.survival, work_.observed, std::move(explanation), work_.belief, arc};
  }
  pending_query_.reset();
  pending_random_.reset();
  pending_event_.reset();
  if (!arc) {
    work_.events.schedule(event.time, EventKind::stranded, event.vertex);
    return;
  }
  work_.events.schedule(event.time, EventKind::depart, event.vertex, *arc);
}

void MissionStepper::depart(const Event& event) {
  const Arc& arc = graph_.arc(event.arc);
  if (closures_.arc_shut(event.arc)) {
    // The team observes its out-neighbours and its links on every arrival, and a closure at this
    // instant comes before its events: it cannot set out through one it has not seen, and one it
    // has seen is refused in choose().
    throw std::logic_error("MissionStepper: the team set out through a closure it had not seen");
  }
  ++record_.steps;
  log(event, trace_ ? fmt::format("→ {} ({:.2f} {})", graph_.vertex(arc.target).id, arc.length,
                                  length_unit(experiment_.scenario()))
                    : "");
  work_.events.schedule(event.time + graph_.arc_time(event.arc, experiment_.scenario().speed), EventKind::arrive,
                        arc.target, event.arc);
}

void MissionStepper::arrive(const Event& event) {
  record_.path_length += graph_.arc(event.arc).length;
  if (closures_.vertex_closed(event.vertex)) { // it closed while the team was on its way
    turn_back(event);
    return;
  }
  returning_ = false;
  current_ = event.vertex;
  log(event, "");
  work_.events.schedule(event.time, EventKind::survival_check, event.vertex);
}

void MissionStepper::check_survival(const Event& event) {
  work_.touched.push_back(event.vertex);
  const std::uint32_t visit = work_.visits[event.vertex]++;
  const std::uint32_t shown_image = shown(event.vertex); // the image of the vertex as the team enters it
  const int danger = world_.danger_on_entry(event.vertex, visit, shown_image);
  last_danger_ = danger;
  const bool survives = danger <= cell_.tau;
  if (trace_) {
    const PoolImage& image = model_.image(shown_image);
    log(event, fmt::format("D={} {} τ={} (visit {}, image {}, p={})", danger, survives ? "≤" : ">", cell_.tau, visit,
                           experiment_.inputs().dataset->images()[image.dataset_index].img_path,
                           pmf_text(image.truth)))
        ->danger = TraceDangerDraw{danger, visit, survives, shown_image};
  }
  const EventKind next = !survives ? EventKind::death
                         : graph_.is_exit(event.vertex) ? EventKind::exit
                                                        : EventKind::observe;
  work_.events.schedule(event.time, next, event.vertex);
}

} // namespace hazsim
