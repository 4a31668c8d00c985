#pragma once
//! \file hazard_spec.hpp
//! What a scenario's `[hazard]` section says about how danger evolves while the team escapes
//! (docs/semantics.md §2.6, scenarios/README.md). `static`, the default, is the paper's building:
//! a vertex's danger never changes during a mission. `linear-spread` is the hazard model of the
//! seed paper's authors' school simulations (basfora/milp_sim, risk/classes/hazard.py): every
//! vertex's hazard grows linearly at its own rate and spreads along the links to its neighbours.
//! `ignition-spread` is the stochastic spread of fire between compartments (Ling & Williamson 1985;
//! Platt, Elms & Buchanan 1994): a burning vertex ignites each neighbour after a random delay, and
//! a burning vertex's level follows a growth schedule in the time since its ignition.

#include "hazsim/core/enum_text.hpp"
#include "hazsim/map/graph.hpp"

#include <cstdint>
#include <optional>
#include <utility>
#include <string>
#include <vector>

namespace hazsim {

enum class HazardModel { static_hazard, linear_spread, ignition_spread };
inline const EnumText<HazardModel> kHazardModelWords{{HazardModel::static_hazard, "static"},
                                                     {HazardModel::linear_spread, "linear-spread"},
                                                     {HazardModel::ignition_spread, "ignition-spread"}};

//! The authors' two named parameter sets: the growth rate of smoke and of fire.
enum class HazardKind { smoke, fire };
inline const EnumText<HazardKind> kHazardKindWords{{HazardKind::smoke, "smoke"}, {HazardKind::fire, "fire"}};

//! The distributions of the linear-spread model in one part of the building (per hazard step).
struct LinearSpreadParameters {
  double growth_mean = 0.3;   //!< ξ_v ~ N(growth_mean, growth_sd²), drawn per vertex and run
  double growth_sd = 0.1;
  double spread_mean = 0.02;  //!< λ_uv = λ_vu ~ N(spread_mean, spread_sd²), drawn per link and run
  double spread_sd = 0.005;
  //! z_v(0), a level 1..5; none: the ground-truth level of the image the vertex shows at the start.
  std::optional<int> initial;
};

//! The authors' defaults: smoke ξ ~ N(0.3, 0.1²), fire ξ ~ N(0.2, 0.05²), both λ ~ N(0.02, 0.005²).
LinearSpreadParameters linear_spread_preset(HazardKind kind);

//! How long a burning vertex takes to ignite a neighbour, along one direction of a link.
enum class SpreadDelay { exponential, lognormal, speed };
inline const EnumText<SpreadDelay> kSpreadDelayWords{
    {SpreadDelay::exponential, "exponential"}, {SpreadDelay::lognormal, "lognormal"}, {SpreadDelay::speed, "speed"}};

//! The delay's parameters in one part of the building; only those of the spec's SpreadDelay are set.
struct SpreadDelayParameters {
  double rate = 0;   //!< exponential: per second (mean delay 1 / rate)
  double median = 0; //!< lognormal: ln delay ~ N(ln median, sigma²), seconds
  double sigma = 0;
  double speed = 0;  //!< speed: the delay is the link's length ÷ speed (m/s), no draw

  //! The mean delay over a link of `length`: which of two parts spreads more slowly.
  double mean_delay(SpreadDelay delay, double length) const;
};

//! The ignition-spread model's keys.
struct IgnitionSpreadSpec {
  SpreadDelay delay = SpreadDelay::exponential;
  SpreadDelayParameters building;             //!< the [hazard] table's
  std::vector<SpreadDelayParameters> segment; //!< per scenario segment, resolved
  std::vector<VertexIndex> ignitions;         //!< listed: these ignite at time 0 in every run
  std::optional<std::uint32_t> ignition_segment; //!< else: `ignition_count` of its vertices, drawn per run
  std::string ignition_segment_name;
  std::uint32_t ignition_count = 1;
  //! (seconds since ignition, level) from 0 on, times increasing: a burning vertex's level.
  std::vector<std::pair<double, int>> stages{{0.0, 3}, {60.0, 4}, {180.0, 5}};
};

//! What a closure shuts: a vertex, an exit (a vertex that must be an exit), or a link (both ways).
enum class ClosureTarget { vertex, exit, link };
inline const EnumText<ClosureTarget> kClosureTargetWords{
    {ClosureTarget::vertex, "vertex"}, {ClosureTarget::exit, "exit"}, {ClosureTarget::link, "link"}};

//! One `[[hazard.closures]]` entry: from its closing time on, a closed vertex cannot be entered and
//! a closed link cannot be set out on (docs/semantics.md §3.8).
struct ClosureSpec {
  ClosureTarget target = ClosureTarget::vertex;
  VertexIndex vertex = kNoVertex; //!< the vertex or exit; a link's first end
  VertexIndex other = kNoVertex;  //!< a link's second end
  std::optional<double> at;       //!< closes at this time (seconds), or
  std::optional<int> level;       //!< when its level (a link: either end's) first reaches this
  bool told = false;              //!< the team learns of it when it closes, wherever it is
  int line = 0;                   //!< of the entry in the scenario file
  std::string name;               //!< for outputs: "exit 7", "vertex 16", "link 16–17"
};

//! "exit 7 at 120 s", "link 16–17 at level 4 (told)".
std::string closure_description(const ClosureSpec& closure);

struct HazardSpec {
  HazardModel model = HazardModel::static_hazard;
  double step = 0; //!< seconds (the scenario's time unit) between hazard steps t and t + 1
  HazardKind kind = HazardKind::smoke;
  LinearSpreadParameters building;             //!< the [hazard] table's: every segment without its own
  std::vector<LinearSpreadParameters> segment; //!< per scenario segment, resolved ([[hazard.segments]] or building)
  std::vector<std::string> segment_names;      //!< the segments that set their own, in the file's order
  int line = 0;                                //!< of the `model` key (else the [hazard] table; 0: absent)
  int step_line = 0;                           //!< of the `step` key
  IgnitionSpreadSpec ignition;                 //!< model = ignition-spread
  std::vector<ClosureSpec> closures;           //!< `[[hazard.closures]]`, in the file's order
  //! `known`: planners are told the model and its parameter distributions (never a run's draws).
  bool known = false;

  //! The levels never change (closures may still happen).
  bool is_static() const { return model == HazardModel::static_hazard; }
  bool has_closures() const { return !closures.empty(); }
  //! Nothing at all happens during a mission: today's model exactly.
  bool is_frozen() const { return is_static() && !has_closures(); }
};

//! One vertex's level change during a run: from `time` on, the vertex is at `level`.
struct LevelChange {
  double time = 0;
  VertexIndex vertex = 0;
  int level = 0;
};

//! One line for outputs: "linear-spread (smoke): a step every 6 s, growth ξ ~ N(0.3, 0.1²), spread
//! λ ~ N(0.02, 0.005²); segments with their own parameters: cafeteria", "ignition-spread: 1
//! ignition drawn per run in segment kitchen, exponential delays (rate 0.05 /s), stages [0 s: 3,
//! 60 s: 4, 180 s: 5]", or "static" for the static hazard; then its closures ("; closures: exit 7
//! at 120 s") and whether the team knows the model.
std::string hazard_description(const HazardSpec& spec);

} // namespace hazsim
