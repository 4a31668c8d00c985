#include "hazsim/planners/optimal_planner.hpp"

#include "hazsim/planners/planner_registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace hazsim {

const ParameterSet<OptimalPlanner::Settings>& OptimalPlanner::parameters() {
  static const ParameterSet<Settings> declared =
      ParameterSet<Settings>()
          .choice("model", &Settings::model, kSolvedModelWords,
                  "the model whose optimum it follows: the scenario's own (each vertex's image from its segment's "
                  "pool) or the team's beliefs (each level from the prior, estimates from the fusion's likelihoods)")
          .integer("max_states", &Settings::max_states, ParameterRange::closed(1, 1'000'000'000),
                   "the most information states it may solve; beyond them the mission fails, naming the limit");
  return declared;
}

OptimalPlanner::OptimalPlanner(const Settings& settings)
    : model_kind_(settings.model), max_states_(static_cast<std::uint64_t>(settings.max_states)) {
  parameters().require(settings, "optimal");
}

bool OptimalPlanner::Problem::operator==(const Problem& other) const {
  const auto rules = [](const InformationSettings& s) {
    return std::tuple(s.tau, s.sensing_range, s.step_cap, s.danger_drawn_once, s.knows_map);
  };
  return graph == other.graph && modality == other.modality && rules(settings) == rules(other.settings) &&
         pools == other.pools;
}

OptimalPlanner::Problem OptimalPlanner::problem_of(const MissionStart& start) const {
  Problem problem{&start.graph, std::string(start.modality),
                  InformationSettings{start.tau, start.sensing_range, start.step_cap, start.danger_drawn_once,
                                      start.modality == "full-knowledge"},
                  {}};
  for (VertexIndex v = 0; v < start.graph.vertex_count(); ++v) {
    problem.pools.push_back(start.observations->pool(v).data());
  }
  return problem;
}

void OptimalPlanner::begin_mission(const MissionStart& start) {
  oracle_ = start.modality == "oracle";
  if (model_kind_ == SolvedModel::beliefs && start.modality == "full-knowledge") {
    throw PlannerError("optimal: model = \"beliefs\" is for modalities that observe, not full-knowledge");
  }
  last_.clear();
  if (oracle_) {
    risk_aware_.begin_mission(start);
    return;
  }
  if (!start.observations || start.step_cap == 0) {
    throw PlannerError("optimal: plans in the scenario's model, so it needs the mission's observation simulator and "
                       "step cap (a mission of a sweep gives both)");
  }
  Problem problem = problem_of(start);
  const auto found = std::find_if(solved_.begin(), solved_.end(), [&](const Solved& s) { return s.problem == problem; });
  if (found != solved_.end()) {
    current_ = &*found;
  } else { // a new cell: solve afresh
    auto model = model_kind_ == SolvedModel::beliefs
                     ? std::make_unique<InformationModel>(
                           InformationModel::beliefs(start.graph, *start.observations, start.prior, problem.settings))
                     : std::make_unique<InformationModel>(start.graph, *start.observations, problem.settings);
    auto solver = std::make_unique<InformationStateSolver>(*model, max_states_);
    current_ = &solved_.emplace_back(Solved{std::move(problem), std::move(model), std::move(solver)});
  }
  answers_.clear();
}

// What the team knows, from the query: the outcome it observed at each vertex (the belief
// matched to the model's outcomes) and its own entries, the answers of the steps before the query's.
std::vector<VertexKnowledge> OptimalPlanner::knowledge_of(const PlanningQuery& query) const {
  std::vector<VertexKnowledge> knowledge(query.graph.vertex_count());
  std::vector<std::uint32_t> entries(query.graph.vertex_count(), 0);
  for (std::size_t step = 0; step < std::min<std::uint64_t>(answers_.size(), query.step); ++step) {
    if (answers_[step] != kNoVertex) {
      ++entries[answers_[step]];
    }
  }
  for (VertexIndex v = 0; v < knowledge.size(); ++v) {
    const bool observed = query.observed.empty() ? current_->problem.settings.knows_map : query.observed[v] != 0;
    if (observed && !current_->model->pool_of(v).uninformative()) {
      const std::optional<std::uint16_t> outcome = current_->model->outcome_of(v, query.beliefs[v]);
      if (!outcome) {
        throw PlannerError(fmt::format("optimal: the belief at vertex {} is none its model's observations give "
                                       "(the query and the observation simulator disagree)",
                                       query.graph.vertex(v).id));
      }
      knowledge[v].observed = static_cast<std::uint16_t>(*outcome + 1);
    }
    const std::uint32_t cap = current_->problem.settings.danger_drawn_once ? 1 : UINT8_MAX;
    knowledge[v].survived = static_cast<std::uint8_t>(std::min(entries[v], cap));
  }
  return knowledge;
}

namespace {

// The candidate it takes: the best (best_candidate). Where every way on is certain death, the
// value is 0 whatever it does, and it walks the one of fewest expected arcs rather than give up
// while a way exists, as every built-in does (the planner contract).
std::size_t chosen_candidate(std::span<const CandidateValue> candidates) {
  const std::size_t best = best_candidate(candidates);
  if (best != candidates.size() || candidates.empty()) {
    return best;
  }
  return static_cast<std::size_t>(
      std::min_element(candidates.begin(), candidates.end(),
                       [](const CandidateValue& a, const CandidateValue& b) { return a.arcs < b.arcs; }) -
      candidates.begin());
}

} // namespace

VertexIndex OptimalPlanner::next_vertex(const PlanningQuery& query) {
  if (oracle_) {
    return risk_aware_.next_vertex(query);
  }
  try {
    last_ = current_->solver->candidates(query.current, query.step, knowledge_of(query));
  } catch (const SolverLimitError& error) {
    throw PlannerError(fmt::format("optimal: {}", error.what()));
  }
  const std::size_t chosen = chosen_candidate(last_);
  last_chosen_ = chosen == last_.size() ? kNoVertex : last_[chosen].vertex;
  answers_.resize(query.step, kNoVertex); // steps it was not asked at entered nothing it knows of
  answers_.push_back(last_chosen_);
  return last_chosen_;
}

std::optional<DecisionExplanation> OptimalPlanner::explain(const PlanningQuery& query) const {
  if (oracle_) {
    return risk_aware_.explain(query);
  }
  DecisionExplanation explanation;
  const std::size_t best = best_candidate(last_);
  std::size_t at_best = 0;
  for (const CandidateValue& c : last_) {
    if (c.survive == 0) {
      continue; // certain death is no way on
    }
    at_best += best != last_.size() && c.value == last_[best].value ? 1 : 0;
    explanation.candidates.push_back(DecisionCandidate{c.vertex, -std::log(c.survive),
                                                       c.value > 0 ? -std::log(c.value / c.survive) : INFINITY, 0,
                                                       kNoVertex, c.value});
  }
  explanation.chosen = last_chosen_;
  explanation.tie = at_best > 1;
  explanation.settled_by = last_chosen_ == kNoVertex     ? "none"
                           : best == last_.size()        ? "certain death everywhere: fewest arcs"
                           : explanation.tie             ? "expected arcs"
                                                         : "value";
  return explanation;
}

void register_optimal_planner(PlannerRegistry& registry) {
  registry.add("optimal",
               "the exact Bayes-optimal policy of the scenario's own model on small maps (the planning limit, "
               "`hazsim solve`); risk-aware under the oracle",
               OptimalPlanner::parameters().specs(), [](const PlannerParameters& parameters) {
                 return std::make_unique<OptimalPlanner>(OptimalPlanner::parameters().settings(parameters));
               });
}

} // namespace hazsim
