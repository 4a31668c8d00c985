#pragma once
//! \file scenario.hpp
//! Scenario files (TOML, read with toml++): the map, starts and exits, hazard segments and their
//! scene pools, τ values, runs, seed, world model, and the planners with their modalities. The
//! keys are documented in scenarios/README.md; `scenarios/iros22.toml` is the paper's experiment.
//!
//! Every problem — a syntax error, an unknown key, a wrong type, a value out of range, an unknown
//! vertex — is an InputError "FILE: line N (key): problem". Checks that need the dataset or the
//! perception caches (scene names, the number of words a human can say) are made by Experiment,
//! which reports the same lines, kept here in `line` fields.

#include "hazsim/core/enum_text.hpp"
#include "hazsim/fusion/fusion.hpp"
#include "hazsim/fusion/prior.hpp"
#include "hazsim/hazard/hazard_spec.hpp"
#include "hazsim/io/toml_table_reader.hpp"
#include "hazsim/map/graph.hpp"
#include "hazsim/sensing/modality.hpp"
#include "hazsim/planners/planner_metrics.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/map_source.hpp"
#include "hazsim/scenario/scenario_source.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace hazsim {

//! How danger is drawn when the team enters a vertex.
enum class WorldModel {
  per_transition, //!< a fresh draw D_j ~ p_j at every entry (the paper's model)
  static_world,   //!< one draw per vertex and run: re-entering a vertex meets the same danger
};

//! How each vertex's image is chosen.
enum class ImageDraw {
  per_run, //!< every run draws one image of the vertex's segment pool
  fixed,   //!< one draw per vertex for the whole experiment (the same images in every run)
};

//! Which results a sweep keeps (the per-cell results are always kept).
enum class RecordsMode {
  all,  //!< every run's record per cell (results.h5 `runs/*`): O(runs · cells) disk
  none, //!< per-cell results only: O(block) memory and disk however many runs
};

//! The words of the scenario keys `world`, `images` and `records`.
inline const EnumText<WorldModel> kWorldModelWords{{WorldModel::per_transition, "per-transition"},
                                                   {WorldModel::static_world, "static"}};
inline const EnumText<ImageDraw> kImageDrawWords{{ImageDraw::per_run, "per-run"}, {ImageDraw::fixed, "fixed"}};
inline const EnumText<RecordsMode> kRecordsModeWords{{RecordsMode::all, "all"}, {RecordsMode::none, "none"}};

inline std::string_view world_model_name(WorldModel model) { return kWorldModelWords.name(model); }
inline std::string_view image_draw_name(ImageDraw draw) { return kImageDrawWords.name(draw); }
inline std::string_view records_mode_name(RecordsMode mode) { return kRecordsModeWords.name(mode); }
//! "all" or "none"; anything else is nullopt.
inline std::optional<RecordsMode> parse_records_mode(std::string_view text) { return kRecordsModeWords.parse(text); }

struct SegmentSpec {
  std::string name;
  std::vector<VertexIndex> vertices;
  std::vector<std::string> scenes; //!< "movie/scene" ids
  std::vector<int> scene_lines;
  std::string file;      //!< the file the table was written in (with `extends`, maybe a base file)
  int line = 0;          //!< of the [[segments]] table
  int vertices_line = 0; //!< of its `vertices` key
};

struct PlannerSpec {
  std::string label; //!< unique within the scenario; names the cells (default: the planner name)
  std::string name;  //!< the registered planner
  PlannerParameters parameters; //!< resolved: every declared parameter, defaults filled in
  //! The per-run metrics its planner declares (PlannerInfo::metrics), copied from the registry
  //! when the scenario is read: the columns its cells add to results.h5.
  std::vector<MetricSpec> metrics;
  std::vector<Modality> modalities;
  std::vector<int> modality_lines;
  std::string file; //!< the file the table was written in (with `extends`, maybe a base file)
  int line = 0;
};

struct Scenario {
  std::filesystem::path file;
  //! What the results record of the scenario: the file's content, or for a file that `extends`
  //! another the merged scenario (ScenarioSource::text, scenario_source.hpp).
  std::string text;
  std::string name;
  std::string description;
  std::uint64_t seed = 0;
  std::uint64_t runs = 0;
  std::vector<int> taus;
  WorldModel world = WorldModel::per_transition;
  ImageDraw images = ImageDraw::per_run;
  std::uint64_t step_cap = 0; //!< arcs walked before a mission is stopped (default 4·|V|)
  double speed = 1.0;         //!< metres per second: arc time = length / speed
  RecordsMode records = RecordsMode::all; //!< what `hazsim sweep` writes besides the cells
  //! `precision = H`: every cell stops once its anytime-valid interval is within H of its rate on
  //! each side (docs/semantics.md §6.4); `runs` is then `max_runs`, by default the runs after which
  //! every cell is that precise whatever its rate (apply_precision_target).
  std::optional<double> precision;
  std::optional<std::uint64_t> max_runs;
  //! On arrival (and at the start) the team observes every not-yet-observed vertex within this
  //! many arcs: 1, the paper's, is the out-neighbours.
  std::uint32_t sensing_range = 1;
  //! p(d): what an unobserved vertex is believed to be, and the prior every fusion starts from
  //! (resolved against the dataset by Experiment into `fusion.prior`). Uniform, the paper's.
  PriorSpec prior;

  Graph graph;                //!< with the scenario's added vertices and links and its exits
  std::string map_source;     //!< what the map was read from, e.g. the files and their SHA-256
  std::string map_content_key; //!< the map files' SHA-256 alone (ResolvedMap::content_key)
  std::vector<VertexIndex> starts;
  std::vector<SegmentSpec> segments;
  std::vector<std::uint32_t> segment_of_vertex;
  std::vector<PlannerSpec> planners;
  //! What every cell is compared with: "LABEL" or "LABEL/MODALITY" ("" = none; scenario/baseline.hpp).
  std::string baseline;
  //! `compare = ["A=B", "baseline", …]`: the paired comparisons each sweep decides sequentially,
  //! stopping their cells once decided (scenario/comparisons.hpp, docs/semantics.md §6.5).
  std::vector<std::string> comparisons;
  //! `python = ["planners.py", …]`: Python files of planners, each relative to the file naming it,
  //! run before the planners are read (session/python_planners.hpp); as absolute paths.
  std::vector<std::string> python_files;
  FusionSettings fusion;       //!< its prior is set from `prior` when the experiment is made
  HazardSpec hazard;           //!< `[hazard]`: static unless the file says otherwise
};

//! With a precision target, `runs` becomes the run cap: `max_runs`, or sequence_runs_for(precision).
void apply_precision_target(Scenario& scenario);

//! The largest sensing range a scenario may give (arcs); any range at least a map's hop diameter
//! observes everything reachable.
inline constexpr std::uint32_t kMaxSensingRange = 1'000'000;

//! Reads and checks a scenario from its merged table (scenario_source.hpp); every problem names the
//! file and line its node was written at. Planner names and parameters are checked against
//! `registry` (and completed with their defaults); the base map is read by `resolve_map`
//! (scenario_loader.hpp's read_referenced_map reads it from disk), so this function does no I/O.
//! load_scenario (scenario_loader.hpp) reads a file.
Scenario parse_scenario(const ScenarioSource& source, const PlannerRegistry& registry, const MapResolver& resolve_map);
//! The same from the text of `file` (which names it in messages); reads files only for `extends`.
Scenario parse_scenario(const std::string& text, const std::filesystem::path& file, const PlannerRegistry& registry,
                        const MapResolver& resolve_map);

//! The top-level keys a study's variant may override (study/family.hpp), in the order they are
//! documented: they change how runs are sensed and drawn, not the map, the hazards or the planners.
//! (The keys a family variant may override are the ScenarioKeys marked overridable: scenario_keys.hpp.)

//! Checks the value of an overridable top-level key as parse_scenario would, reporting problems
//! through `reader` (at the node's line, under `key`); std::invalid_argument for another key.
void check_override(const TomlTableReader& reader, std::string_view key, const toml::node& node);

//! The unit of lengths on the scenario's map: "m", or "arcs" when the map has no lengths
//! (Graph::lengths_are_arcs: a map of ids and links only).
std::string_view length_unit(const Scenario& scenario);
//! The unit of mission times: "s" (metres at `speed` m/s), or, on a map without lengths, "arcs"
//! (speed 1) or "arcs/speed" — a speed in m/s means nothing there.
std::string_view time_unit(const Scenario& scenario);

//! Whether any modality of the scenario needs the vision or the language cache.
bool scenario_needs_vision(const Scenario& scenario);
bool scenario_needs_language(const Scenario& scenario);
//! Whether any modality is VLt-k, which needs the tempering exponents.
bool scenario_needs_tempering(const Scenario& scenario);

//! The resolved scenario (defaults filled in, ids instead of indices) as one JSON object.
std::string resolved_scenario_json(const Scenario& scenario);

} // namespace hazsim
