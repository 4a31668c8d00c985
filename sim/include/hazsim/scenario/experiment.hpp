#pragma once
//! \file experiment.hpp
//! A scenario resolved against the data: each segment's pool of test-set images, the observation
//! model built from the perception caches, and the cells — one per (planner, modality, τ) — that a
//! sweep runs. Resolution makes the checks that need the data (scene names, test split, vision
//! predictions, the words a human can say), reporting the scenario's lines.

#include "hazsim/data/dataset.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/map/undirected_adjacency.hpp"
#include "hazsim/sensing/observation_model.hpp"
#include "hazsim/scenario/baseline.hpp"
#include "hazsim/scenario/comparisons.hpp"
#include "hazsim/scenario/scenario.hpp"
#include "hazsim/vision/vision_cache.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace hazsim {

//! One cell of the sweep.
struct Cell {
  std::uint32_t planner = 0; //!< index into Scenario::planners
  Modality modality;
  int tau = 0;
};

//! The caches an experiment reads, with what to say about where they came from.
struct PerceptionInputs {
  const Dataset* dataset = nullptr;
  const LanguageCache* language = nullptr; //!< null when no modality needs words
  const VisionCache* vision = nullptr;     //!< null when no modality needs vision
  const FusionTempering* tempering = nullptr; //!< null when no modality is VLt-k
  std::string dataset_file, language_file, vision_file, tempering_file;
};

//! One paired comparison of two cells at the same τ that a sweep decides (scenario/comparisons.hpp).
struct CellComparison {
  std::size_t cell = 0;
  std::size_t against = 0;
  //! Against the cell's baseline (its counts are CellTotals::versus_baseline), or an "A=B" entry's
  //! (CellTotals::versus_compared).
  bool with_baseline = false;
};

class Experiment {
public:
  //! Resolves `scenario`; InputError (with the scenario's line) when it does not fit the data.
  Experiment(Scenario scenario, const PerceptionInputs& inputs);

  const Scenario& scenario() const { return scenario_; }
  const Graph& graph() const { return scenario_.graph; }
  const ObservationModel& observations() const { return *observations_; }
  const PerceptionInputs& inputs() const { return inputs_; }

  //! Cells in order: planners as listed, each planner's modalities as listed, τ as listed.
  const std::vector<Cell>& cells() const { return cells_; }
  //! "risk-aware/VL-10/τ=3".
  std::string cell_name(std::size_t cell) const;
  //! The cell of planner label `planner`, modality name `modality` and τ, if there is one.
  std::optional<std::size_t> find_cell(std::string_view planner, std::string_view modality, int tau) const;
  //! The same, or a UsageError that names a few of the cells there are.
  std::size_t require_cell(std::string_view planner, std::string_view modality, int tau) const;
  //! The baseline cell with the same τ (scenario/baseline.hpp: the planner and modality the key
  //! `baseline` names), if there is a baseline and `cell` is not it.
  std::optional<std::size_t> baseline_cell(std::size_t cell) const;
  //! The comparisons of the key `compare`, entry after entry, each entry's τ in the scenario's order.
  const std::vector<CellComparison>& comparisons() const { return comparisons_; }
  //! The cell an "A=B" entry compares `cell` with (it is that entry's A), if one does.
  std::optional<std::size_t> compared_cell(std::size_t cell) const { return compared_[cell]; }

  //! Pool images (ObservationModel indices) of a segment.
  std::span<const std::uint32_t> pool(std::uint32_t segment) const { return pools_[segment]; }
  //! With ImageDraw::fixed: each vertex's pool image for every run.
  std::span<const std::uint32_t> fixed_images() const { return fixed_images_; }

  //! Under an evolving hazard (docs/semantics.md §3.7): the pool images of ground-truth `level`
  //! (1..5) that a vertex of `segment` shows at that level — its segment's pool images of that
  //! level, or, where the pool holds none, every test image of that level.
  std::span<const std::uint32_t> level_pool(std::uint32_t segment, int level) const {
    return level_pools_[segment][static_cast<std::size_t>(level - 1)];
  }
  //! Under an evolving hazard: the latest time a mission can still run (step_cap times the longest
  //! arc's time), so each run's hazard is computed up to it and no further.
  double hazard_horizon() const { return hazard_horizon_; }
  //! Under an evolving hazard: the map's links, either way, along which the hazard spreads.
  const UndirectedAdjacency& hazard_adjacency() const { return hazard_adjacency_; }

  //! True when the vision cache is the calibrated surrogate, not a real CNN's outputs.
  bool vision_is_surrogate() const { return inputs_.vision && inputs_.vision->is_surrogate(); }
  //! Where the vision estimates come from: "surrogate", "import", or "none" when no modality uses them.
  std::string_view vision_source() const { return inputs_.vision ? std::string_view(inputs_.vision->source) : "none"; }

private:
  void resolve_pools();
  //! Every test image's pool index per level, for the levels some segment's pool lacks.
  std::array<std::vector<std::uint32_t>, kDangerLevels> missing_levels() const;
  void resolve_hazard();
  void check_modalities() const;
  void build_cells();
  void build_comparisons();

  Scenario scenario_;
  PerceptionInputs inputs_;
  std::vector<std::vector<std::uint32_t>> pools_;
  std::vector<std::uint32_t> pool_dataset_images_;
  std::optional<ObservationModel> observations_;
  std::vector<Cell> cells_;
  std::optional<CellReference> baseline_;
  std::vector<CellComparison> comparisons_;
  std::vector<std::optional<std::size_t>> compared_; // per cell
  std::vector<std::uint32_t> fixed_images_;
  std::vector<std::array<std::vector<std::uint32_t>, kDangerLevels>> level_pools_;
  double hazard_horizon_ = 0;
  UndirectedAdjacency hazard_adjacency_;
};


//! The SHA-256 key of everything that determines a sweep's results (resolved scenario, dataset,
//! caches' keys, hazsim's version): equal keys mean equal results. Recorded in results.h5 and the
//! sweep journal, which refuses to resume a sweep of other inputs.
std::string sweep_inputs_key(const Experiment& experiment);

} // namespace hazsim
