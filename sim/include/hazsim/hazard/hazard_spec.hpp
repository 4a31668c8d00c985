#pragma once
//! \file hazard_spec.hpp
//! What a scenario's `[hazard]` section says about how danger evolves while the team escapes
//! (docs/semantics.md §2.6, scenarios/README.md). `static`, the default, is the paper's building:
//! a vertex's danger never changes during a mission. `linear-spread` is the hazard model of the
//! seed paper's authors' school simulations (basfora/milp_sim, risk/classes/hazard.py): every
//! vertex's hazard grows linearly at its own rate and spreads along the links to its neighbours.

#include "hazsim/core/enum_text.hpp"

#include <optional>
#include <string>
#include <vector>

namespace hazsim {

enum class HazardModel { static_hazard, linear_spread };
inline const EnumText<HazardModel> kHazardModelWords{{HazardModel::static_hazard, "static"},
                                                     {HazardModel::linear_spread, "linear-spread"}};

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

struct HazardSpec {
  HazardModel model = HazardModel::static_hazard;
  double step = 0; //!< seconds (the scenario's time unit) between hazard steps t and t + 1
  HazardKind kind = HazardKind::smoke;
  LinearSpreadParameters building;             //!< the [hazard] table's: every segment without its own
  std::vector<LinearSpreadParameters> segment; //!< per scenario segment, resolved ([[hazard.segments]] or building)
  std::vector<std::string> segment_names;      //!< the segments that set their own, in the file's order
  int line = 0;                                //!< of the `model` key (else the [hazard] table; 0: absent)
  int step_line = 0;                           //!< of the `step` key

  bool is_static() const { return model == HazardModel::static_hazard; }
};

//! One line for outputs: "linear-spread (smoke): a step every 6 s, growth ξ ~ N(0.3, 0.1²), spread
//! λ ~ N(0.02, 0.005²); segments with their own: cafeteria", or "static" for the static hazard.
std::string hazard_description(const HazardSpec& spec);

} // namespace hazsim
