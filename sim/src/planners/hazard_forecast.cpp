#include "hazsim/planners/hazard_forecast.hpp"

#include "hazsim/hazard/ignition_spread.hpp"
#include "hazsim/hazard/linear_spread.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hazsim {
namespace {

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }
double normal_pdf(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * std::numbers::pi); }
// An antiderivative of Φ.
double integral_of_normal_cdf(double x) { return x * normal_cdf(x) + normal_pdf(x); }

// P(U + X < c) for U ~ U(−½, ½) and X ~ N(mean, sd²).
double uniform_plus_normal_below(double c, double mean, double sd) {
  if (sd == 0) {
    return std::clamp(c - mean + 0.5, 0.0, 1.0);
  }
  const double p = sd * (integral_of_normal_cdf((c + 0.5 - mean) / sd) - integral_of_normal_cdf((c - 0.5 - mean) / sd));
  return std::clamp(p, 0.0, 1.0);
}

// The level of the growth schedule `since` seconds after ignition.
int stage_level(const std::vector<std::pair<double, int>>& stages, double since) {
  int level = stages.front().second;
  for (const auto& [time, stage] : stages) {
    if (time <= since) {
      level = stage;
    }
  }
  return level;
}

// The least time since ignition at which the schedule reaches level d or above (+∞ if it never does).
double time_to_reach(const std::vector<std::pair<double, int>>& stages, int d) {
  for (const auto& [time, stage] : stages) {
    if (stage >= d) {
      return time;
    }
  }
  return std::numeric_limits<double>::infinity();
}

} // namespace

HazardForecast::HazardForecast(const KnownHazard& hazard, const Graph& graph)
    : spec_(&hazard.spec), graph_(&graph), adjacency_(graph) {
  const HazardSpec& spec = hazard.spec;
  const std::span<const std::uint32_t> segment = hazard.segment_of_vertex;
  const std::size_t n = graph.vertex_count();
  if (spec.model == HazardModel::linear_spread) {
    step_mean_.assign(n, 0.0);
    step_sd_.assign(n, 0.0);
    for (VertexIndex v = 0; v < n; ++v) {
      const LinearSpreadParameters& own = spec.segment[segment[v]];
      double mean = own.growth_mean;
      for (const VertexIndex u : adjacency_.neighbours(v)) {
        mean += link_parameters(spec, segment[v], segment[u]).spread_mean * spec.segment[segment[u]].growth_mean;
      }
      step_mean_[v] = mean;
      step_sd_[v] = own.growth_sd;
    }
  } else if (spec.model == HazardModel::ignition_spread) {
    slot_delay_.resize(adjacency_.slot_count());
    slot_length_.resize(adjacency_.slot_count());
    for (VertexIndex v = 0; v < n; ++v) {
      for (std::uint32_t slot = adjacency_.first(v); slot < adjacency_.first(v + 1); ++slot) {
        const VertexIndex u = adjacency_.neighbour(slot);
        slot_length_[slot] = joining_link_length(graph, v, u);
        slot_delay_[slot] = delay_parameters(spec.ignition, segment[v], segment[u], slot_length_[slot]);
      }
    }
  }
}

bool HazardForecast::made_for(const KnownHazard& hazard, const Graph& graph) const {
  return spec_ == &hazard.spec && graph_ == &graph;
}

double HazardForecast::survival(const PlanningQuery& query, VertexIndex v, double arrival) const {
  const double seen = query.observed_at.empty() ? 0.0 : query.observed_at[v];
  const double observed = seen == kNeverObserved ? 0.0 : seen;
  if (query.tau >= kDangerLevels || arrival <= observed) {
    return query.survival[v];
  }
  switch (spec_->model) {
  case HazardModel::linear_spread: return linear_spread_survival(query, v, observed, arrival);
  case HazardModel::ignition_spread: return ignition_survival(query, v, observed, arrival);
  case HazardModel::static_hazard: break;
  }
  return query.survival[v];
}

double HazardForecast::linear_spread_survival(const PlanningQuery& query, VertexIndex v, double observed,
                                              double arrival) const {
  // The hazard steps between the observation and the arrival (a step happens at multiples of `step`).
  const double steps = std::floor(arrival / spec_->step) - std::floor(observed / spec_->step);
  if (steps <= 0) {
    return query.survival[v];
  }
  const double mean = steps * step_mean_[v], sd = steps * step_sd_[v];
  double survival = 0;
  for (int d = 1; d <= kDangerLevels; ++d) {
    survival += query.beliefs[v][d - 1] * uniform_plus_normal_below(query.tau + 0.5 - d, mean, sd);
  }
  return survival;
}

double HazardForecast::delay_cdf(std::uint32_t slot, double elapsed) const {
  if (elapsed <= 0) {
    return 0;
  }
  const SpreadDelayParameters& p = slot_delay_[slot];
  switch (spec_->ignition.delay) {
  case SpreadDelay::exponential: return 1 - std::exp(-p.rate * elapsed);
  case SpreadDelay::lognormal: return normal_cdf((std::log(elapsed) - std::log(p.median)) / p.sigma);
  case SpreadDelay::speed: return elapsed >= slot_length_[slot] / p.speed ? 1.0 : 0.0;
  }
  return 0;
}

double HazardForecast::ignition_survival(const PlanningQuery& query, VertexIndex v, double observed,
                                         double arrival) const {
  const auto& stages = spec_->ignition.stages;
  const int first_stage = stages.front().second;
  const auto burning = [&](VertexIndex u) {
    double p = 0;
    for (int d = first_stage; d <= kDangerLevels; ++d) {
      p += query.beliefs[u][d - 1];
    }
    return p;
  };
  // Not burning when observed: it ignites by the arrival if some burning neighbour's fire crosses.
  double stays_unburnt = 1;
  for (std::uint32_t slot = adjacency_.first(v); slot < adjacency_.first(v + 1); ++slot) {
    const VertexIndex u = adjacency_.neighbour(slot);
    const double seen = query.observed_at.empty() ? 0.0 : query.observed_at[u];
    const double since = arrival - (seen == kNeverObserved ? 0.0 : seen);
    stays_unburnt *= 1 - burning(u) * delay_cdf(slot, since);
  }
  const double elapsed = arrival - observed;
  double survival = 0;
  for (int d = 1; d <= kDangerLevels; ++d) {
    const double belief = query.beliefs[v][d - 1];
    if (belief == 0) {
      continue;
    }
    if (d >= first_stage) { // burning: on along the schedule from the earliest moment it shows d
      const int level = std::max(d, stage_level(stages, time_to_reach(stages, d) + elapsed));
      survival += level <= query.tau ? belief : 0.0;
    } else {
      const int ignited = std::max(d, first_stage);
      survival += belief * (d <= query.tau ? stays_unburnt : 0.0) + belief * (1 - stays_unburnt) * (ignited <= query.tau ? 1.0 : 0.0);
    }
  }
  return survival;
}

} // namespace hazsim
