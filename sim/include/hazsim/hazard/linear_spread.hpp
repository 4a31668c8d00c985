#pragma once
//! \file linear_spread.hpp
//! The linear-spread hazard of one run (hazard_spec.hpp). At hazard step t = 1, 2, … (each
//! `step` seconds after the last)
//!
//!     z_v(t) = ξ_v·t + z_v(0) + Σ_u e_vu·λ_vu·z_u(t−1)
//!
//! over the neighbours u of v (a link either way: e_vu = 1), with z_u(t−1) the previous step's
//! unrounded value, as in the authors' code, saturated at ±kZLimit (far beyond any level's
//! boundary; only a run that would overflow meets it). The level of v at step t is z_v(t) rounded half to
//! even (Python's `round`, which the authors use) and saturated to 1..5. The draws come from
//! counter-based streams keyed by (run, vertex) and (run, link), never by cell or thread, so run r
//! has the same hazard under every planner and modality.

#include "hazsim/hazard/hazard_spec.hpp"
#include "hazsim/map/undirected_adjacency.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace hazsim {

//! |z| never exceeds this: the parameters' bounds (scenarios/README.md) keep every term of the
//! recursion finite below it, so no run overflows.
inline constexpr double kZLimit = 1e12;

//! One run's parameters, drawn from the spec's distributions.
struct LinearSpreadDraws {
  std::vector<double> growth;  //!< ξ_v per vertex
  std::vector<double> spread;  //!< λ per neighbour slot of the adjacency (the same in both slots of a link)
  std::vector<double> initial; //!< z_v(0) per vertex, a level 1..5
};

//! The draws of `run`. A link inside a segment takes that segment's spread distribution; a link
//! between two segments the one with the smaller `spread_mean` (a boundary is as tight as its
//! tighter side, so a segment set to spread_mean = 0 stays sealed). `start_levels` gives z_v(0)
//! for vertices whose segment sets no `initial`.
LinearSpreadDraws draw_linear_spread(const HazardSpec& spec, const UndirectedAdjacency& adjacency,
                                     std::span<const std::uint32_t> segment_of_vertex,
                                     std::span<const int> start_levels, std::uint64_t seed, std::uint64_t run);

//! A level 1..5 from z: rounded half to even, then saturated.
int hazard_level(double z);

//! The parameters a link between vertices of segments a and b draws its λ from: the segment that
//! spreads less (the lower spread_mean; a tie: the lower segment index).
const LinearSpreadParameters& link_parameters(const HazardSpec& spec, std::uint32_t a, std::uint32_t b);

//! The trajectory z(0), z(1), …, one step at a time.
class LinearSpread {
public:
  LinearSpread(const UndirectedAdjacency& adjacency, LinearSpreadDraws draws);

  std::uint64_t step() const { return step_; }
  std::span<const double> z() const { return z_; }
  int level(VertexIndex v) const { return levels_[v]; }
  //! The vertices whose level the last advance() changed, in increasing order.
  std::span<const VertexIndex> changed() const { return changed_; }
  const LinearSpreadDraws& draws() const { return draws_; }
  //! z(t) → z(t + 1).
  void advance();
  //! Every level is 5 and no draw is negative: z never decreases, so no level changes again.
  bool settled() const;

private:
  const UndirectedAdjacency* adjacency_;
  LinearSpreadDraws draws_;
  std::vector<double> z_, next_;
  std::vector<int> levels_;
  std::vector<VertexIndex> changed_;
  std::uint64_t step_ = 0;
  bool never_decreases_ = true;
};

} // namespace hazsim
