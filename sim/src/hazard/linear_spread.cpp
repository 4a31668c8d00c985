#include "hazsim/hazard/linear_spread.hpp"

#include "hazsim/core/danger.hpp"
#include "hazsim/core/rng.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hazsim {
namespace {

double normal_draw(RandomStream stream, double mean, double sd) { return mean + sd * stream.normal(); }

} // namespace

const LinearSpreadParameters& link_parameters(const HazardSpec& spec, std::uint32_t a, std::uint32_t b) {
  const LinearSpreadParameters& first = spec.segment[a];
  const LinearSpreadParameters& second = spec.segment[b];
  if (a == b) {
    return first;
  }
  if (first.spread_mean != second.spread_mean) {
    return first.spread_mean < second.spread_mean ? first : second;
  }
  return spec.segment[std::min(a, b)]; // a tie: the lower segment, whichever end is v
}

int hazard_level(double z) {
  double rounded = std::round(z); // half away from zero …
  if (std::abs(z - std::trunc(z)) == 0.5) {
    rounded = 2.0 * std::round(z / 2.0); // … except a half, which goes to the even neighbour
  }
  return static_cast<int>(std::clamp(rounded, 1.0, static_cast<double>(kDangerLevels)));
}

LinearSpreadDraws draw_linear_spread(const HazardSpec& spec, const UndirectedAdjacency& adjacency,
                                     std::span<const std::uint32_t> segment_of_vertex,
                                     std::span<const int> start_levels, std::uint64_t seed, std::uint64_t run) {
  const std::size_t n = adjacency.vertex_count();
  if (segment_of_vertex.size() != n || start_levels.size() != n) {
    throw std::invalid_argument("draw_linear_spread: one segment and one start level per vertex");
  }
  LinearSpreadDraws draws;
  draws.growth.resize(n);
  draws.initial.resize(n);
  draws.spread.resize(adjacency.slot_count());
  for (VertexIndex v = 0; v < n; ++v) {
    const LinearSpreadParameters& own = spec.segment[segment_of_vertex[v]];
    draws.growth[v] = normal_draw(RandomStream(seed, RandomPurpose::hazard_growth, run, v), own.growth_mean, own.growth_sd);
    draws.initial[v] = own.initial ? *own.initial : start_levels[v];
    for (std::uint32_t slot = adjacency.first(v); slot < adjacency.first(v + 1); ++slot) {
      const VertexIndex u = adjacency.neighbour(slot);
      if (u < v) {
        continue; // drawn from v's lower end; copied below
      }
      const LinearSpreadParameters& link = link_parameters(spec, segment_of_vertex[v], segment_of_vertex[u]);
      const double lambda =
          normal_draw(RandomStream(seed, RandomPurpose::hazard_spread, run, v, u), link.spread_mean, link.spread_sd);
      draws.spread[slot] = lambda;
      draws.spread[adjacency.reverse(slot)] = lambda;
    }
  }
  return draws;
}

LinearSpread::LinearSpread(const UndirectedAdjacency& adjacency, LinearSpreadDraws draws)
    : adjacency_(&adjacency), draws_(std::move(draws)), z_(draws_.initial), next_(z_.size()), levels_(z_.size()) {
  if (draws_.growth.size() != adjacency.vertex_count() || draws_.initial.size() != adjacency.vertex_count() ||
      draws_.spread.size() != adjacency.slot_count()) {
    throw std::invalid_argument("LinearSpread: draws of another map");
  }
  const auto negative = [](double x) { return x < 0; };
  std::transform(z_.begin(), z_.end(), levels_.begin(), hazard_level);
  never_decreases_ = std::none_of(draws_.growth.begin(), draws_.growth.end(), negative) &&
                     std::none_of(draws_.spread.begin(), draws_.spread.end(), negative);
}

void LinearSpread::advance() {
  const double t = static_cast<double>(step_ + 1);
  for (VertexIndex v = 0; v < z_.size(); ++v) {
    double spread = 0;
    for (std::uint32_t slot = adjacency_->first(v); slot < adjacency_->first(v + 1); ++slot) {
      spread += draws_.spread[slot] * z_[adjacency_->neighbour(slot)];
    }
    // Saturated far beyond any level's boundary (a level is 5 from 4.5 on), so that a run of huge
    // spread coefficients can never overflow to ±∞ and then NaN (inf − inf): the authors' Python
    // would stop there, with round(inf) raising OverflowError.
    next_[v] = std::clamp(draws_.growth[v] * t + draws_.initial[v] + spread, -kZLimit, kZLimit);
  }
  z_.swap(next_);
  ++step_;
  changed_.clear();
  for (VertexIndex v = 0; v < z_.size(); ++v) {
    const int level = hazard_level(z_[v]);
    if (level != levels_[v]) {
      levels_[v] = level;
      changed_.push_back(v);
    }
  }
}

bool LinearSpread::settled() const {
  return never_decreases_ &&
         std::all_of(levels_.begin(), levels_.end(), [](int level) { return level == kDangerLevels; });
}

} // namespace hazsim
