#pragma once
//! \file risk_aware_planner.hpp
//! The paper's receding-horizon heuristic (Sec. VIII-A): weight entering vertex j by
//! −log ŝ_j, find the safest path from the current vertex to any exit (the path maximising
//! Π ŝ_j) by one multi-target search from the exits, and take its first arc; the mission then
//! observes and asks again.
//!
//! ŝ_j is clamped below at ε (parameter `epsilon`, default 1e-6) before the logarithm: a belief
//! that rules survival out (full knowledge of a vertex above τ, an oracle PMF with no mass ≤ τ)
//! would otherwise give an infinite weight, and every path through such vertices would tie at
//! infinity; with the clamp each such vertex costs −log ε ≈ 13.8, so the planner still prefers
//! crossing one deadly vertex to crossing two when nothing else is left. Ties: see path_search.hpp.
//!
//! Parameter `search`: "incremental" (the default) keeps one IncrementalTargetSearch per τ across
//! missions and, at each replan, recomputes the weights of the vertices the query lists as changed
//! and settles only what the current vertex needs; "full" reruns TargetSearch over all weights when
//! the belief revision changes (the reference). Both give the same decisions and explanations
//! (tests/map/incremental_target_search_test.cpp).

#include "hazsim/map/graph_identity.hpp"
#include "hazsim/map/incremental_target_search.hpp"
#include "hazsim/map/path_search.hpp"
#include "hazsim/planners/closure_aware_search.hpp"
#include "hazsim/planners/planner.hpp"
#include "hazsim/planners/planner_parameters.hpp"

#include <span>
#include <utility>
#include <vector>

namespace hazsim {

class PlannerRegistry;

//! How the risk-aware planner searches: both give the same answers.
enum class SearchMode { incremental, full };
inline const EnumText<SearchMode> kSearchModeWords{{SearchMode::incremental, "incremental"}, {SearchMode::full, "full"}};

//! The parameter `epsilon` of the planners that weigh vertices by survival_weight: ŝ is clamped
//! below at ε, in (0, 1).
inline const SharedParameter kEpsilonParameter{"epsilon", ParameterRange::open(0, 1),
                                               "estimated survival is clamped below at epsilon before the logarithm"};

class RiskAwarePlanner final : public Planner {
public:
  static constexpr double kDefaultEpsilon = 1e-6;
  struct Settings {
    double epsilon = kDefaultEpsilon;
    SearchMode search = SearchMode::incremental;
  };
  //! Its parameters, declared once (planner_parameters.hpp).
  static const ParameterSet<Settings>& parameters();

  //! std::invalid_argument for settings outside the declared ranges (ε in (0, 1)).
  explicit RiskAwarePlanner(const Settings& settings);
  RiskAwarePlanner();
  RiskAwarePlanner(double epsilon, SearchMode mode = SearchMode::incremental);

  void begin_mission(const MissionStart& start) override;
  VertexIndex next_vertex(const PlanningQuery& query) override;
  //! Every out-neighbour that reaches an exit, with its step cost and its best way out.
  std::optional<DecisionExplanation> explain(const PlanningQuery& query) const override;

  //! The weight of entering a vertex whose estimated survival is ŝ: −log clamp(ŝ, ε, 1), never negative.
  double weight(double survival) const;

  //! Vertices the incremental searches have expanded since they last started over (their work; 0
  //! in full mode). They start over only when the map changes, so across a sweep this grows.
  std::uint64_t search_expansions() const;

private:
  void search_fully(const PlanningQuery& query);
  void search_incrementally(const PlanningQuery& query);

  double epsilon_;
  SearchMode mode_;
  std::vector<double> entry_cost_; // full mode; the incremental search keeps its own
  TargetSearch search_;
  // Once the team knows of a closure, every replan of the mission searches fully around them
  // (closures are rare and permanent; the incremental search knows vertex costs only).
  ClosureAwareSearch around_;
  bool around_closures_ = false;
  // One incremental search per τ met on this map, each with the survival its weights were
  // computed from. A slot's first query is searched and checkpointed; every later mission at that
  // τ rolls the search back to the checkpoint and repairs only where its first beliefs differ from
  // the checkpoint's — the first search shared by the runs of a cell (and by the cells of one τ),
  // not redone per mission. The sweep runs every cell for one run before the next run, so one
  // planner sees τ change at every mission: one slot per τ keeps each warm.
  struct SearchSlot {
    int tau = 0;
    IncrementalTargetSearch search;
    std::vector<double> weighed_survival;    // what every weight of `search` was computed from
    std::vector<double> checkpoint_survival; // the same at the checkpoint (empty before it)
    // The vertices whose weighed survival may differ from the checkpoint's, each once: a mission
    // start puts back only these, so that it costs what changed, not the map.
    std::vector<VertexIndex> dirty;
    std::vector<std::uint8_t> is_dirty;
    // The checkpoint mission's PlanningQuery::start_survival (NaN: not one value) and the vertices
    // it had set by then: with another mission that began at the same value, the two differ at
    // most there and where that one set ŝ.
    double checkpoint_start_survival = 0;
    std::vector<VertexIndex> checkpoint_set;
  };
  // Settling more vertices to explain a decision changes no answer (the labels' fixed point is
  // unique), so explain() may do it although it is const.
  mutable std::vector<SearchSlot> slots_;
  SearchSlot* slot_ = nullptr; // the mission's slot, chosen at its first query
  // The map the slots are on (graph_identity.hpp) and its exits, compared once per mission.
  GraphIdentity weighed_map_;
  std::vector<VertexIndex> weighed_exits_;
  bool same_map_as_searched(const PlanningQuery& query) const;
  SearchSlot& slot_for(const PlanningQuery& query);
  void start_slot(SearchSlot& slot, const PlanningQuery& query);
  //! entry_cost_ = the weight of every survival.
  void fill_entry_costs(std::span<const double> survival);
  void reweigh(SearchSlot& slot, VertexIndex v, double survival);
  void reweigh_all(SearchSlot& slot, std::span<const double> survival);
  void roll_back(SearchSlot& slot, const PlanningQuery& query);
  std::uint64_t searched_revision_ = 0;
  bool searched_ = false;
};

//! −log clamp(ŝ, ε, 1): the weight of entering a vertex of estimated survival ŝ, finite and ≥ 0
//! (every planner that runs the risk-aware search weighs vertices so).
double survival_weight(double survival, double epsilon);
//! Registers `risk-aware` (parameters: epsilon, search).
void register_risk_aware_planner(PlannerRegistry& registry);

} // namespace hazsim
