#include "hazsim/study/spatial_coupling_fit.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/fusion/prior.hpp"
#include "hazsim/map/undirected_adjacency.hpp"
#include "hazsim/scenario/scenario_loader.hpp"
#include "hazsim/study/scenario_generator.hpp"

#include <cmath>
#include <map>
#include <optional>

namespace hazsim {
namespace {

using PairCounts = std::array<DangerPmf, kDangerLevels>; // [a][b]: level a at u, b at v

// The share of each ground-truth level among a scene's images, per scene id.
std::map<std::string, DangerVotes, std::less<>> levels_of_scenes(const Dataset& dataset) {
  std::map<std::string, DangerVotes, std::less<>> levels;
  for (const auto& image : dataset.images()) {
    levels[dataset.scenes()[image.scene_index].id()][static_cast<std::size_t>(image.mode - 1)] += 1;
  }
  return levels;
}

// The share of each ground-truth level among the images of a segment's pool.
DangerPmf pool_levels(const GeneratedSegment& segment, const std::map<std::string, DangerVotes, std::less<>>& scenes) {
  DangerVotes votes{};
  for (const std::string& scene : segment.scenes) {
    const DangerVotes& counted = scenes.at(scene); // resolve_generator checked every scene
    for (int a = 0; a < kDangerLevels; ++a) {
      votes[a] += counted[a];
    }
  }
  return pmf_from_votes(votes);
}

// Per vertex, the distribution of the ground-truth level of the image its pool gives: a listed
// segment's for its vertices, the remaining vertices' segment's (if any) for the others.
std::vector<DangerPmf> vertex_levels(const GeneratedHazards& hazards, std::size_t vertices,
                                     const std::map<std::string, DangerVotes, std::less<>>& scenes) {
  std::vector<std::optional<DangerPmf>> levels(vertices);
  const GeneratedSegment* remaining = nullptr;
  for (const GeneratedSegment& segment : hazards.segments) {
    if (segment.remaining) {
      remaining = &segment;
      continue;
    }
    const DangerPmf pool = pool_levels(segment, scenes);
    for (VertexIndex v : segment.vertices) {
      levels[v] = pool;
    }
  }
  const std::optional<DangerPmf> rest = remaining ? std::optional(pool_levels(*remaining, scenes)) : std::nullopt;
  std::vector<DangerPmf> result(vertices);
  for (std::size_t v = 0; v < vertices; ++v) {
    if (!levels[v] && !rest) {
      throw std::logic_error("a generated scenario left a vertex without a segment");
    }
    result[v] = levels[v] ? *levels[v] : *rest;
  }
  return result;
}

double log_likelihood(const PairCounts& counts, const DangerPmf& prior, double lambda) {
  double sum = 0;
  for (int a = 0; a < kDangerLevels; ++a) {
    for (int b = 0; b < kDangerLevels; ++b) {
      if (counts[a][b] > 0) {
        sum += counts[a][b] * std::log(lambda * (a == b ? 1.0 : 0.0) + (1 - lambda) * prior[a]);
      }
    }
  }
  return sum;
}

} // namespace

double fit_coupling_to_counts(const PairCounts& counts, const DangerPmf& prior) {
  // d/dλ Σ c log(λ[a=b] + (1−λ)P(a)) = Σ c ([a=b] − P(a)) / (λ[a=b] + (1−λ)P(a)), decreasing in λ.
  const auto slope = [&](double lambda) {
    double sum = 0;
    for (int a = 0; a < kDangerLevels; ++a) {
      for (int b = 0; b < kDangerLevels; ++b) {
        const double same = a == b ? 1.0 : 0.0;
        const double p = lambda * same + (1 - lambda) * prior[a];
        if (counts[a][b] > 0) {
          sum += counts[a][b] * (same - prior[a]) / p;
        }
      }
    }
    return sum;
  };
  double low = 0, high = 1 - 1e-12;
  if (slope(low) <= 0) {
    return 0;
  }
  if (slope(high) >= 0) {
    return high;
  }
  for (int step = 0; step < 100; ++step) {
    const double middle = 0.5 * (low + high);
    (slope(middle) > 0 ? low : high) = middle;
  }
  return 0.5 * (low + high);
}

SpatialCouplingFit fit_spatial_coupling(std::span<const FamilySpec> families, const Dataset& dataset,
                                        const PlannerRegistry& registry) {
  SpatialCouplingFit fit;
  PairCounts counts{};
  const auto scenes = levels_of_scenes(dataset);
  bool first = true;
  for (const FamilySpec& family : families) {
    const Scenario base = load_scenario(family.base, registry);
    const DangerPmf prior = prior_pmf(base.prior, dataset);
    if (first) {
      fit.prior = prior;
      first = false;
    } else if (prior != fit.prior) {
      throw InputError(family.file.string(), "base", "its base scenario's prior (" + base.prior.name() +
                                                         ") differs from the other families': one λ fits one prior");
    }
    const ResolvedGenerator generator = resolve_generator(family, dataset);
    const UndirectedAdjacency near(base.graph);
    for (std::uint32_t index = 0; index < family.count; ++index) {
      const GeneratedHazards hazards = generate_hazards(generator, base, index, family.file.string());
      const std::vector<DangerPmf> levels = vertex_levels(hazards, base.graph.vertex_count(), scenes);
      for (VertexIndex u = 0; u < levels.size(); ++u) {
        for (VertexIndex v : near.neighbours(u)) {
          for (int a = 0; a < kDangerLevels; ++a) {
            for (int b = 0; b < kDangerLevels; ++b) {
              counts[a][b] += levels[u][a] * levels[v][b];
            }
          }
        }
      }
      fit.pairs += static_cast<double>(near.slot_count());
      ++fit.scenarios;
    }
    fit.families.push_back(family.name);
  }
  if (fit.pairs == 0) {
    throw UsageError("fitting the spatial coupling needs at least one scenario with neighbouring vertices");
  }
  fit.coupling = fit_coupling_to_counts(counts, fit.prior);
  fit.log_likelihood = log_likelihood(counts, fit.prior, fit.coupling) / fit.pairs;
  fit.independent_log_likelihood = log_likelihood(counts, fit.prior, 0) / fit.pairs;
  for (int a = 0; a < kDangerLevels; ++a) {
    fit.same_level += counts[a][a] / fit.pairs;
  }
  return fit;
}

} // namespace hazsim
