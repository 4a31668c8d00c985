#include "hazsim/planners/information_model.hpp"

#include "hazsim/fusion/fusion.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace hazsim {
namespace {

// Beliefs fused in another order differ in the last bits only; anything closer than this is one.
constexpr double kSameBelief = 1e-9;

bool same_belief(const DangerPmf& a, const DangerPmf& b) {
  for (std::size_t d = 0; d < a.size(); ++d) {
    if (std::abs(a[d] - b[d]) > kSameBelief) {
      return false;
    }
  }
  return true;
}

std::uint16_t intern(std::vector<DangerPmf>& beliefs, const DangerPmf& belief) {
  for (std::size_t id = 0; id < beliefs.size(); ++id) {
    if (same_belief(beliefs[id], belief)) {
      return static_cast<std::uint16_t>(id);
    }
  }
  if (beliefs.size() == UINT16_MAX) {
    throw std::length_error("a pool's observations may give more than 65,535 distinct beliefs");
  }
  beliefs.push_back(belief);
  return static_cast<std::uint16_t>(beliefs.size() - 1);
}

// Each outcome's posterior over the pool's distinct survival values (the classes are sorted by
// survival, so equal values are adjacent), normalised and interned: equal ids, one state.
void assign_survival_classes(PoolModel& pool) {
  std::vector<std::vector<double>> posteriors;
  for (std::size_t outcome = 0; outcome < pool.beliefs.size(); ++outcome) {
    std::vector<double> posterior;
    double total = 0;
    for (std::size_t c = 0; c < pool.classes.size(); ++c) {
      double mass = 0;
      for (const auto& [id, p] : pool.classes[c].outcomes) {
        mass += id == outcome ? p * pool.classes[c].count : 0;
      }
      if (c == 0 || pool.classes[c].survival != pool.classes[c - 1].survival) {
        posterior.push_back(0);
      }
      posterior.back() += mass;
      total += mass;
    }
    for (double& p : posterior) {
      p /= total;
    }
    std::size_t id = 0;
    while (id < posteriors.size() && !std::equal(posterior.begin(), posterior.end(), posteriors[id].begin(),
                                                 [](double a, double b) { return std::abs(a - b) <= 1e-12; })) {
      ++id;
    }
    if (id == posteriors.size()) {
      posteriors.push_back(std::move(posterior));
    }
    pool.survival_class.push_back(static_cast<std::uint16_t>(id));
  }
}

PoolModel pool_model(std::span<const std::uint32_t> images, const ObservationSimulator& simulator, int tau) {
  PoolModel pool;
  // Classes keyed by what tells images apart: survival, then the outcome distribution.
  std::map<std::pair<double, std::vector<std::pair<std::uint16_t, double>>>, double> counted;
  for (const std::uint32_t image : images) {
    std::map<std::uint16_t, double> outcomes; // merged when two word multisets fuse to one belief
    for (const BeliefOutcome& outcome : simulator.outcomes(image)) {
      outcomes[intern(pool.beliefs, outcome.belief)] += outcome.probability;
    }
    counted[{survival_probability(simulator.truth(image), tau), {outcomes.begin(), outcomes.end()}}] += 1;
  }
  for (auto& [key, count] : counted) {
    pool.classes.push_back(ImageClass{key.first, count, key.second});
  }
  assign_survival_classes(pool);
  return pool;
}

} // namespace

InformationModel::InformationModel(const Graph& graph, const ObservationSimulator& simulator,
                                   const InformationSettings& settings)
    : graph_(graph), settings_(settings), pool_of_vertex_(graph.vertex_count()) {
  std::map<std::vector<std::uint32_t>, std::uint32_t> pool_index;
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    const std::span<const std::uint32_t> images = simulator.pool(v);
    std::vector<std::uint32_t> key(images.begin(), images.end());
    const auto [found, inserted] = pool_index.try_emplace(std::move(key), static_cast<std::uint32_t>(pools_.size()));
    if (inserted) {
      pools_.push_back(pool_model(images, simulator, settings.tau));
    }
    pool_of_vertex_[v] = found->second;
  }
}

InformationModel::InformationModel(const Graph& graph, const InformationSettings& settings)
    : graph_(graph), settings_(settings), pool_of_vertex_(graph.vertex_count(), 0) {}

InformationModel InformationModel::beliefs(const Graph& graph, const ObservationSimulator& simulator,
                                           const DangerPmf& prior, const InformationSettings& settings) {
  if (settings.knows_map) {
    throw std::invalid_argument("the belief model is for modalities that observe");
  }
  InformationModel model(graph, settings);
  PoolModel pool; // one for every vertex: the level is the hidden "image"
  for (int level = 1; level <= kDangerLevels; ++level) {
    const double p = prior[static_cast<std::size_t>(level - 1)];
    if (p == 0) {
      continue;
    }
    std::map<std::uint16_t, double> outcomes;
    for (const BeliefOutcome& outcome : simulator.belief_model_outcomes(level)) {
      if (outcome.probability > 0) {
        outcomes[intern(pool.beliefs, outcome.belief)] += outcome.probability;
      }
    }
    pool.classes.push_back(ImageClass{level <= settings.tau ? 1.0 : 0.0, p, {outcomes.begin(), outcomes.end()}});
  }
  // Classes sorted by survival, as pool_model's are (the survival classes rely on it).
  std::stable_sort(pool.classes.begin(), pool.classes.end(),
                   [](const ImageClass& a, const ImageClass& b) { return a.survival < b.survival; });
  assign_survival_classes(pool);
  model.pools_.push_back(std::move(pool));
  return model;
}

std::optional<std::uint16_t> InformationModel::outcome_of(VertexIndex v, const DangerPmf& belief) const {
  const std::vector<DangerPmf>& beliefs = pool_of(v).beliefs;
  for (std::size_t id = 0; id < beliefs.size(); ++id) {
    if (same_belief(beliefs[id], belief)) {
      return static_cast<std::uint16_t>(id);
    }
  }
  return std::nullopt;
}

} // namespace hazsim
