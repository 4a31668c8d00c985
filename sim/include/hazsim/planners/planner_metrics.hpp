#pragma once
//! \file planner_metrics.hpp
//! A planner's own per-run metrics, declared at registration (PlannerInfo::metrics) so that the
//! columns of results.h5 are known before any planner is made. After every mission the planner
//! reports one finite number per declared metric (Planner::report_metrics); a sweep keeps them
//! per cell and run as `runs/metrics/<cell>/<name>` (docs/data-formats.md). A metric must be a
//! function of the mission — of its queries and random streams, never of timing — so that the
//! results stay the same on any thread count.

#include <optional>
#include <string>
#include <string_view>

namespace hazsim {

//! The declaration of one metric.
struct MetricSpec {
  std::string name; //!< a lowercase identifier, [a-z][a-z0-9_]*: the name of its results.h5 column
  std::string doc;  //!< one line: what is counted or measured
};

//! Why `name` cannot name a metric (a clause, e.g. "is not a lowercase identifier"), or nothing.
std::optional<std::string> metric_name_refusal(std::string_view name);

} // namespace hazsim
