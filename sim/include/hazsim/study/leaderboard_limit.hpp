#pragma once
//! \file leaderboard_limit.hpp
//! The planning limit on a leaderboard set (`solve_max_states`): for every member scenario ×
//! modality × τ, the exact optimal success under the scenario's own model (solve/mission_solver.hpp,
//! `hazsim solve`), or a refusal where the solver would need more than the set's information states;
//! and each planner's regret against it (LimitComparison, computed in leaderboard.cpp).
//!
//! The optima are exact, not simulated: a planner's regret is the optimum minus its simulated
//! success, so its interval is the planner's sampling error alone. Each member's optima are kept in
//! sets/<set>/limit/<NNN>.json and reused while the member's sweep inputs key (scenario, data,
//! caches, hazsim version) and the state limit are the same; sets/<set>/limit.csv lists every cell
//! with its information states and solving time.

#include "hazsim/core/stats.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/study/study.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hazsim {

//! One member × modality × τ: its optimum, or why there is none.
struct LimitCell {
  std::string modality;
  int tau = 0;
  std::optional<double> success; //!< the mean over the member's starts; none: refused
  std::uint64_t states = 0;      //!< information states (oracle: image assignments) solved
  double seconds = 0;            //!< solving time, wall clock (not reproducible; everything else is)
  std::string refusal;           //!< the solver's reason, when refused
};

struct MemberLimit {
  std::vector<LimitCell> cells;
  //! The cell of modality at τ, solved or refused; null when it was not asked for.
  const LimitCell* cell(std::string_view modality, int tau) const;
  //! The optimum of modality at τ, if solved.
  std::optional<double> optimum(std::string_view modality, int tau) const;
};

//! The optima of every member × modality × τ (members in order), solved or read from the cache
//! in `directory` (sets/<set>/limit); writes `directory`.csv beside it. The cells of a member are
//! solved concurrently; their values do not depend on it.
std::vector<MemberLimit> solve_set_limit(const std::vector<StudyMember>& members,
                                         const std::vector<std::string>& modalities, const std::vector<int>& taus,
                                         std::uint64_t max_states, const std::filesystem::path& directory,
                                         const ExperimentFiles& files, const PlannerRegistry& registry);

//! A planner's row against the limit, over the members solved (at the row's τ, or at every τ).
struct LimitComparison {
  std::uint32_t solved = 0, members = 0;
  std::optional<double> optimal_rate; //!< the mean optimum over the members solved
  //! optimal − planner, run by run over the solved members' runs, with its 95 % interval.
  std::optional<MeanEstimate> regret;
  //! (optimal − reference) / (reference's oracle − reference), same modality and members: how
  //! much of the oracle's headroom any planner with this information can reach (delta method).
  std::optional<MeanEstimate> achievable_share;
};

} // namespace hazsim
