#include "hazsim/planners/spatial_beliefs.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hazsim {
namespace {

void normalise(DangerPmf& pmf) {
  double sum = 0;
  for (double p : pmf) {
    sum += p;
  }
  for (double& p : pmf) {
    p /= sum;
  }
}

constexpr DangerPmf kFlat{1.0, 1.0, 1.0, 1.0, 1.0};

} // namespace

SpatialBeliefs::SpatialBeliefs(SpatialBeliefSettings settings) : settings_(settings) {
  if (!(settings.coupling >= 0 && settings.coupling < 1) || settings.iterations == 0 || !(settings.tolerance >= 0)) {
    throw std::invalid_argument("spatial beliefs: coupling must lie in [0, 1), iterations ≥ 1, tolerance ≥ 0");
  }
}

void SpatialBeliefs::propagate(const DangerPmf& f, const DangerPmf& prior, DangerPmf& out) const {
  const double lambda = settings_.coupling;
  double total = 0;
  for (double x : f) {
    total += x;
  }
  for (int b = 0; b < kDangerLevels; ++b) {
    // Σ_a f(a) ψ(a, b) = λ f(b) / P(b) + (1 − λ) Σ_a f(a); a level the prior rules out has no
    // "same level" term (f(b) is 0 there for an unobserved vertex anyway).
    out[b] = (prior[b] > 0 ? lambda * f[b] / prior[b] : 0.0) + (1 - lambda) * total;
  }
  normalise(out);
}

std::span<const DangerPmf> SpatialBeliefs::spread(const Graph& graph, std::span<const DangerPmf> beliefs,
                                                  std::span<const std::uint8_t> observed, const DangerPmf& prior) {
  const std::size_t n = graph.vertex_count();
  if (!adjacency_map_.matches(graph)) {
    adjacency_ = UndirectedAdjacency(graph);
    adjacency_map_.remember(graph);
  }
  result_.assign(beliefs.begin(), beliefs.end());
  last_sweeps_ = 0;
  if (settings_.coupling == 0) {
    for (VertexIndex v = 0; v < n; ++v) {
      if (!observed[v]) {
        result_[v] = prior;
      }
    }
    return result_;
  }
  gather_evidence(beliefs, observed, prior);
  pass_messages(observed, prior);
  marginals(observed, prior);
  return result_;
}

void SpatialBeliefs::gather_evidence(std::span<const DangerPmf> beliefs, std::span<const std::uint8_t> observed,
                                     const DangerPmf& prior) {
  const UndirectedAdjacency& near = adjacency_;
  const std::size_t n = observed.size();
  evidence_.assign(n, kFlat);
  for (VertexIndex u = 0; u < n; ++u) {
    if (observed[u]) {
      continue;
    }
    for (std::uint32_t slot = near.first(u); slot < near.first(u + 1); ++slot) {
      const std::uint32_t o = near.neighbour(slot);
      if (observed[o]) {
        DangerPmf factor;
        propagate(beliefs[o], prior, factor);
        for (int a = 0; a < kDangerLevels; ++a) {
          evidence_[u][a] *= factor[a];
        }
      }
    }
    normalise(evidence_[u]);
  }
}

void SpatialBeliefs::pass_messages(std::span<const std::uint8_t> observed, const DangerPmf& prior) {
  const UndirectedAdjacency& near = adjacency_;
  const std::size_t n = observed.size();
  message_.assign(near.slot_count(), DangerPmf{0.2, 0.2, 0.2, 0.2, 0.2});
  DangerPmf f, updated;
  for (std::uint32_t sweep = 0; sweep < settings_.iterations; ++sweep) {
    double moved = 0;
    for (VertexIndex u = 0; u < n; ++u) {
      if (observed[u]) {
        continue;
      }
      for (std::uint32_t out = near.first(u); out < near.first(u + 1); ++out) {
        if (observed[near.neighbour(out)]) {
          continue;
        }
        // f(a) = P(a) e_u(a) Π over u's other unobserved neighbours w of m_{w→u}(a).
        for (int a = 0; a < kDangerLevels; ++a) {
          f[a] = prior[a] * evidence_[u][a];
        }
        for (std::uint32_t in = near.first(u); in < near.first(u + 1); ++in) {
          if (in != out && !observed[near.neighbour(in)]) {
            for (int a = 0; a < kDangerLevels; ++a) {
              f[a] *= message_[in][a];
            }
          }
        }
        normalise(f);
        propagate(f, prior, updated);
        DangerPmf& stored = message_[near.reverse(out)]; // u → v, kept in v's list
        for (int a = 0; a < kDangerLevels; ++a) {
          moved = std::max(moved, std::abs(updated[a] - stored[a]));
        }
        stored = updated;
      }
    }
    last_sweeps_ = sweep + 1;
    if (moved <= settings_.tolerance) {
      break;
    }
  }
}

void SpatialBeliefs::marginals(std::span<const std::uint8_t> observed, const DangerPmf& prior) {
  const UndirectedAdjacency& near = adjacency_;
  for (VertexIndex u = 0; u < observed.size(); ++u) {
    if (observed[u]) {
      continue;
    }
    DangerPmf& marginal = result_[u];
    for (int a = 0; a < kDangerLevels; ++a) {
      marginal[a] = prior[a] * evidence_[u][a];
    }
    for (std::uint32_t in = near.first(u); in < near.first(u + 1); ++in) {
      if (!observed[near.neighbour(in)]) {
        for (int a = 0; a < kDangerLevels; ++a) {
          marginal[a] *= message_[in][a];
        }
      }
    }
    normalise(marginal);
  }
}

} // namespace hazsim
