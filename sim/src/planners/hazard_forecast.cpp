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

} // namespace

HazardForecast::HazardForecast(const KnownHazard& hazard, const Graph& graph)
    : spec_(&hazard.spec), graph_(&graph), segment_of_vertex_(hazard.segment_of_vertex), adjacency_(graph) {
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
  } else if (spec.model == HazardModel::ignition_spread && spec.ignition.ignition_segment) {
    for (VertexIndex v = 0; v < n; ++v) {
      if (segment[v] == *spec.ignition.ignition_segment) {
        ignition_pool_.push_back(v);
      }
    }
  }
}

void HazardForecast::sample_fires(std::uint64_t seed, std::uint32_t samples) {
  if (spec_->model != HazardModel::ignition_spread) {
    return;
  }
  samples_ = samples;
  const std::size_t n = graph_->vertex_count();
  ignition_time_.resize(samples * n);
  for (std::uint32_t m = 0; m < samples; ++m) { // sample m is "run" m of the planner's own seed
    const IgnitionSpreadDraws fire =
        draw_ignition_spread(*spec_, *graph_, adjacency_, segment_of_vertex_, ignition_pool_, seed, m);
    std::copy(fire.ignition.begin(), fire.ignition.end(), ignition_time_.begin() + static_cast<std::ptrdiff_t>(m * n));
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
  case HazardModel::ignition_spread:
    return samples_ > 0 ? ignition_survival(query, v, observed, arrival) : query.survival[v];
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

double HazardForecast::ignition_survival(const PlanningQuery& query, VertexIndex v, double observed,
                                         double arrival) const {
  const auto& stages = spec_->ignition.stages;
  const std::size_t n = graph_->vertex_count();
  double survival = 0;
  for (int d = 1; d <= kDangerLevels; ++d) {
    const double belief = query.beliefs[v][d - 1];
    if (belief == 0) {
      continue;
    }
    // The fires that agree with seeing d at t_obs: v not yet burning, or burning no longer than the
    // stages take to pass d. When none does, every fire counts (the observation is not the model's).
    std::uint32_t agreeing = 0, surviving = 0, all_surviving = 0;
    for (std::uint32_t m = 0; m < samples_; ++m) {
      const double ignited = ignition_time_[m * n + v];
      const int level = ignited <= arrival ? std::max(d, stage_level(stages, arrival - ignited)) : d;
      const bool survives = level <= query.tau;
      all_surviving += survives ? 1 : 0;
      if (ignited > observed || stage_level(stages, observed - ignited) <= d) {
        ++agreeing;
        surviving += survives ? 1 : 0;
      }
    }
    survival += belief * (agreeing > 0 ? static_cast<double>(surviving) / agreeing
                                       : static_cast<double>(all_surviving) / samples_);
  }
  return survival;
}

} // namespace hazsim
