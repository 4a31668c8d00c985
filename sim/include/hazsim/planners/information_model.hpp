#pragma once
//! \file information_model.hpp
//! The generative model an exact planner plans in (docs/semantics.md §4, "The planning limit"):
//! for every vertex, the images it may show (its pool, each drawn with equal probability and
//! independently of every other vertex), and for each image the survival of entering it at τ and
//! the beliefs an observation of it may leave, with their probabilities. Images that survive alike
//! and whose observations are distributed alike are one class: nothing the team can learn tells
//! them apart. Beliefs are identified across the images of a pool (outcome ids), so that what the
//! team knows of a vertex is one small number: which belief it observed there.

#include "hazsim/core/danger.hpp"
#include "hazsim/core/enum_text.hpp"
#include "hazsim/map/graph.hpp"
#include "hazsim/planners/observation_simulator.hpp"

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace hazsim {

//! Which model an exact planner plans in: the scenario's own (each vertex's image from its pool),
//! or the team's belief model (each vertex's level from the prior, estimates from the fusion's
//! likelihoods).
enum class SolvedModel { scenario, beliefs };
inline const EnumText<SolvedModel> kSolvedModelWords{{SolvedModel::scenario, "scenario"},
                                                     {SolvedModel::beliefs, "beliefs"}};

//! What the model needs beyond the pools: the planning problem's rules.
struct InformationSettings {
  int tau = 0;
  std::uint32_t sensing_range = 1;
  std::uint64_t step_cap = 0;
  bool danger_drawn_once = false; //!< the static world: one danger draw per vertex and run
  bool knows_map = false;         //!< every vertex is observed at the start (full-knowledge)
};

//! Images of one pool that no observation or survival tells apart.
struct ImageClass {
  double survival = 0; //!< s(I) = P(D ≤ τ) for each entry
  double count = 0;    //!< how many of the pool's images it holds
  //! (outcome id, probability) of what an observation shows, over the pool's outcomes.
  std::vector<std::pair<std::uint16_t, double>> outcomes;
};

//! One pool's classes and the beliefs its observations may give (indexed by outcome id).
struct PoolModel {
  std::vector<ImageClass> classes;
  std::vector<DangerPmf> beliefs;
  //! Per outcome id: which outcomes leave the same posterior over the pool's survival values
  //! (equal ids). A vertex is observed once, and afterwards only the survival of entering it
  //! matters, so outcomes with one such id are one state: told apart, they would only multiply
  //! the states (every outcome of a pool that survives alike is one, for instance).
  std::vector<std::uint16_t> survival_class;
  //! Whether every outcome leaves the same posterior: then observing changes nothing that matters.
  bool uninformative() const {
    for (const std::uint16_t id : survival_class) {
      if (id != 0) {
        return false;
      }
    }
    return true;
  }
};

class InformationModel {
public:
  //! Gathers the pools of `graph`'s vertices from `simulator` (vertices with the same pool share
  //! one PoolModel). Throws std::length_error when a pool has more than 65,535 distinct outcomes.
  InformationModel(const Graph& graph, const ObservationSimulator& simulator, const InformationSettings& settings);

  //! The team's own belief model instead (docs/semantics.md §4): every vertex's danger level drawn
  //! from `prior`, its observations from the likelihoods the fusion uses
  //! (ObservationSimulator::belief_model_outcomes), and entering it survived exactly when the
  //! level is at most τ. Knows-the-map settings are refused (std::invalid_argument).
  static InformationModel beliefs(const Graph& graph, const ObservationSimulator& simulator, const DangerPmf& prior,
                                  const InformationSettings& settings);

  const Graph& graph() const { return graph_; }
  const InformationSettings& settings() const { return settings_; }
  const PoolModel& pool_of(VertexIndex v) const { return pools_[pool_of_vertex_[v]]; }
  //! The outcome id of `belief` at v: the pool's outcome within 1e-9 in every level, if any.
  std::optional<std::uint16_t> outcome_of(VertexIndex v, const DangerPmf& belief) const;

private:
  InformationModel(const Graph& graph, const InformationSettings& settings);
  const Graph& graph_;
  InformationSettings settings_;
  std::vector<std::uint32_t> pool_of_vertex_;
  std::vector<PoolModel> pools_;
};

} // namespace hazsim
