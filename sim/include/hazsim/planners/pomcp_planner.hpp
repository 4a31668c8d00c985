#pragma once
//! \file pomcp_planner.hpp
//! Monte Carlo tree search over beliefs: POMCP (Silver & Veness 2010, "Monte-Carlo Planning in
//! Large POMDPs", NIPS), i.e. UCT (Kocsis & Szepesvári 2006) over histories, each simulation
//! starting from a state sampled from the team's belief.
//!
//! A simulation's state (a particle) is a world: every vertex the team has not observed shows an
//! image drawn with the query's ObservationSimulator — from the prior (`unknown = "prior"`, the
//! default) or from its segment's pool (`"pools"`), as the hindsight planner's parameter says
//! (unknown_images.hpp) — and entering it survives with that image's Σ_{d≤τ} p_j(d); an observed
//! vertex keeps the team's ŝ_j. Images are drawn when a simulation first needs them (the same
//! distribution as drawing all, fewer draws). The tree (pomcp_tree.hpp) branches on the action (an
//! out-arc whose target reaches an exit) and on the observation made on arriving: for each vertex
//! within the sensing range (hop_distances.hpp) not observed at the root nor earlier in the
//! simulation, in increasing (arcs, index) order, the simulator's `observe(image, words)` and
//! whether its ŝ under τ falls below 0.5 — one bit per vertex; the key is those bits. UCT's
//! constant is `exploration` (default 1) times V̂ = exp(−cost(current)), the risk-aware estimate
//! of the root's survival: Silver & Veness set the constant to the range of the values, and these
//! values are survival probabilities on the scale of V̂ (about 0.01 at τ = 1 on the school), not
//! of [0, 1]. A history new to the tree gets a node and a rollout: the risk-aware policy of the
//! root beliefs (one TargetSearch on −log max(ŝ, ε) per decision gives every vertex its successor
//! on its safest way out), scoring the product of the particle's survival along it — the expected
//! value of the rollout rather than one sampled death, which has less variance; in the tree too
//! an action's value is its target's survival times the value below. A simulation is worth 0 if
//! it does not reach an exit within `depth` arcs (0: the query's arcs left, or 4·|V| when the query
//! does not say). Entering a vertex twice multiplies its survival twice (the per-transition world).
//!
//! The answer is the root action of highest mean value (ties: more visits, then the lower index),
//! except that the risk-aware choice (the root policy's first arc) is kept unless that mean beats
//! its own by more than `confidence` standard errors of the difference (default 2; 0: the plain
//! highest mean); kNoVertex when no out-neighbour reaches an exit. Why not POMCP's plain highest
//! mean: survival does not count arcs, so where the team believes its surroundings safe every
//! action is worth about the same and noise decides — and the mean of a developed subtree (UCT
//! still exploring below) lies under that of a detour whose continuation is a fresh rollout. The
//! team then walked back and forth: on a generated 9 × 9 grid (not a scored scenario; 256
//! simulations, VL-10) up to 128 arcs per mission at τ = 4 with confidence 0, 7 with 2, 6 for
//! risk-aware. More simulations shrink the standard errors below that bias again: with 1024, 13.
//!
//! After the real step the tree descends to the child of the action taken and of the real
//! observation (the same bits, from the team's new ŝ of the newly observed vertices) and keeps that
//! subtree; a query that does not continue the last one (another step, vertex, τ or graph, or
//! beliefs changed where the team had already looked) starts afresh, as does begin_mission.
//! Everything random comes from `query.random`: the same queries give the same answers.
//!
//! Without an ObservationSimulator (a replay) or an observed mask, and when every vertex is
//! observed (full-knowledge, the oracle: nothing more can be learnt, and the safest path is then
//! the optimal policy), it answers as the risk-aware planner. Memory: the tree holds at most
//! `max_nodes` nodes; at the cap it stops growing, and a history new to the tree is scored by a
//! rollout without a node. Cost per decision: one TargetSearch (O(|E| log |V|)) and `simulations`
//! descents, each O(depth of the tree · (out-degree + vertices in range · observe)) plus a rollout
//! of O(arcs to the exit). On the school (54 vertices, VL-10, one thread) a call took 0.36 ms with
//! the default 256 simulations, 0.97 ms with 512 (docs/semantics.md, the planners).

#include "hazsim/map/path_search.hpp"
#include "hazsim/planners/closure_aware_search.hpp"
#include "hazsim/planners/planner.hpp"
#include "hazsim/planners/pomcp_tree.hpp"
#include "hazsim/planners/unknown_images.hpp"

#include "hazsim/planners/planner_parameters.hpp"

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace hazsim {

class PlannerRegistry;

class PomcpPlanner final : public Planner {
public:
  struct Settings {
    std::int64_t simulations = 256;
    double exploration = 1.0;
    double confidence = 2.0;
    UnknownImages unknown = UnknownImages::prior;
    std::int64_t depth = 0; //!< 0: the arcs left, or 4·|V|
    std::int64_t max_nodes = 1 << 16;
    double epsilon = 1e-6;
  };
  //! Its parameters, declared once (planner_parameters.hpp).
  static const ParameterSet<Settings>& parameters();
  //! std::invalid_argument for settings outside the declared ranges.
  explicit PomcpPlanner(const Settings& settings);

  void begin_mission(const MissionStart& start) override;
  VertexIndex next_vertex(const PlanningQuery& query) override;
  //! predicted_success: the success its first decision expected, in its own model (the root's
  //! best mean; the risk-aware estimate where it did not search).
  void report_metrics(std::span<double> values) const override;

  //! The tree after the last decision (node 0 its root; empty after a risk-aware answer).
  const PomcpTree& tree() const { return tree_; }
  //! Nodes the last decision kept from the one before (0: it started afresh).
  std::size_t kept_nodes() const { return kept_nodes_; }

private:
  bool continues_last_decision(const PlanningQuery& query, std::size_t& action);
  bool reuse_tree(const PlanningQuery& query);
  void remember(const PlanningQuery& query, VertexIndex chosen);
  void forget();
  void search_root_policy(const PlanningQuery& query);
  VertexIndex successor(const Graph& graph, VertexIndex v);
  std::uint32_t add_node(const Graph& graph, VertexIndex v);
  const std::vector<VertexIndex>& in_range(const Graph& graph, VertexIndex v, std::uint32_t range);
  std::uint32_t image(const PlanningQuery& query, VertexIndex v);
  double entry_survival(const PlanningQuery& query, VertexIndex v);
  void observe_around(const PlanningQuery& query, VertexIndex v, std::string& key);
  double simulate(const PlanningQuery& query, std::uint32_t node, std::uint64_t arcs);
  double rollout(const PlanningQuery& query, VertexIndex v, std::uint64_t arcs);
  VertexIndex choose(VertexIndex safest) const;

  Settings settings_;
  // The root policy of the current decision.
  std::vector<double> weights_;
  ClosureAwareSearch search_; // around the closures the team knows of (a known-shut arc costs +∞)
  std::vector<VertexIndex> successor_; // memo of best successors; kUnset before first asked
  // The vertices within sensing range of each vertex, computed when first needed in a mission.
  std::vector<std::vector<VertexIndex>> range_;
  std::vector<std::uint8_t> range_known_;
  std::uint32_t range_of_ = 0;
  // The current simulation's particle: the image and observation of a vertex count for the
  // simulation whose stamp they carry.
  std::uint32_t stamp_ = 0;
  std::vector<std::uint32_t> image_;
  std::vector<std::uint32_t> image_stamp_;
  std::vector<std::uint32_t> seen_stamp_;
  std::vector<VertexIndex> targets_; // scratch of add_node
  double exploration_ = 0; // UCT's constant in this decision
  std::optional<double> predicted_; // the mission's first decision's expected success
  PomcpTree tree_;
  // What the last decision was made on, to carry its tree over.
  bool have_tree_ = false;
  const Graph* last_graph_ = nullptr; // only compared, never in a key
  std::uint64_t last_step_ = 0;
  int last_tau_ = 0;
  VertexIndex last_choice_ = kNoVertex;
  std::vector<std::uint8_t> last_observed_;
  std::vector<double> last_survival_;
  std::string real_key_;
  std::size_t kept_nodes_ = 0;
};

//! Registers `pomcp` (parameters: simulations, exploration, confidence, unknown, depth, max_nodes, epsilon).
void register_pomcp_planner(PlannerRegistry& registry);

} // namespace hazsim
