#pragma once
//! \file optimal_planner.hpp
//! `optimal`: the Bayes-optimal policy of the scenario's own model (docs/semantics.md §4, "The
//! planning limit"), the one `hazsim solve` values. At each decision it rebuilds what the team
//! knows from the query — which belief it observed at each vertex, matched to the outcomes the
//! ObservationSimulator says an observation may give, and how many times it has entered each
//! vertex on its own walk — and takes the out-neighbour of the highest exact value
//! (information_state_solver.hpp, best_candidate). The solver's memo is kept across the missions
//! of a cell, so only the first mission of each cell pays for solving. Under the oracle the
//! safest path is optimal (every image is known, re-entering never helps), and `optimal` is the
//! risk-aware planner decision for decision. It plans in the static model: under an evolving
//! hazard or with closures it is not optimal. With `model = "beliefs"` it follows the optimum of
//! the team's own belief model instead (InformationModel::beliefs).

#include "hazsim/planners/information_model.hpp"
#include "hazsim/planners/information_state_solver.hpp"
#include "hazsim/planners/planner.hpp"
#include "hazsim/planners/planner_parameters.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hazsim {

class PlannerRegistry;


class OptimalPlanner final : public Planner {
public:
  struct Settings {
    SolvedModel model = SolvedModel::scenario;
    std::int64_t max_states = 2'000'000;
  };
  static const ParameterSet<Settings>& parameters();
  explicit OptimalPlanner(const Settings& settings);

  void begin_mission(const MissionStart& start) override;
  VertexIndex next_vertex(const PlanningQuery& query) override;
  //! Every way on that may be survived, with its exact value (DecisionCandidate::value).
  std::optional<DecisionExplanation> explain(const PlanningQuery& query) const override;

private:
  //! What identifies the problem solved: the solver is rebuilt only when it changes.
  struct Problem {
    const Graph* graph = nullptr;
    std::string modality;
    InformationSettings settings;
    std::vector<const std::uint32_t*> pools; // each vertex's pool (the scenario's, stable per cell)
    bool operator==(const Problem& other) const;
  };
  Problem problem_of(const MissionStart& start) const;
  std::vector<VertexKnowledge> knowledge_of(const PlanningQuery& query) const;

  SolvedModel model_kind_;
  std::uint64_t max_states_;
  bool oracle_ = false;
  RiskAwarePlanner risk_aware_; // the oracle's optimum
  // One solved problem per cell: a sweep's thread asks the same planner for every cell in turn.
  struct Solved {
    Problem problem;
    std::unique_ptr<InformationModel> model;
    std::unique_ptr<InformationStateSolver> solver;
  };
  std::vector<Solved> solved_;
  Solved* current_ = nullptr; // this mission's
  // Its answers at this mission's steps 0, 1, …: a query at step s follows the answers of the
  // steps before it (the team entered each), so asking again at a step replaces that step's answer.
  std::vector<VertexIndex> answers_;
  std::vector<CandidateValue> last_;   // the last decision's candidates, for explain()
  VertexIndex last_chosen_ = kNoVertex;
};

void register_optimal_planner(PlannerRegistry& registry);

} // namespace hazsim
