// `hazsim fit spatial FAMILY.toml…`: the coupling λ of the spatial planners' spreading beliefs,
// fitted on generated families (study/spatial_coupling_fit.hpp).

#include "commands.hpp"

#include "hazsim/core/paths.hpp"
#include "hazsim/study/spatial_coupling_fit.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <memory>

namespace hazsim::cli {
namespace {

struct FitSpatialOptions {
  std::vector<std::string> families;
  std::string dataset;
  bool json = false;
};

void fit_spatial(const FitSpatialOptions& options) {
  std::vector<FamilySpec> families;
  for (const std::string& file : options.families) {
    families.push_back(load_family(file));
  }
  const Dataset dataset = Dataset::load(paths::dataset_file(options.dataset));
  const SpatialCouplingFit fit = fit_spatial_coupling(families, dataset, PlannerRegistry::with_builtins());
  if (options.json) {
    fmt::print("{{\"coupling\": {:.17g}, \"log_likelihood\": {:.17g}, \"independent_log_likelihood\": {:.17g}, "
               "\"same_level\": {:.17g}, \"scenarios\": {}, \"pairs\": {:.17g}, \"families\": [\"{}\"]}}\n",
               fit.coupling, fit.log_likelihood, fit.independent_log_likelihood, fit.same_level, fit.scenarios,
               fit.pairs, fmt::join(fit.families, "\", \""));
    return;
  }
  fmt::print("coupling = {:.4f}\n", fit.coupling);
  fmt::print("fitted on {} scenarios of {} ({:.0f} ordered neighbour pairs), prior [{:.3g}]\n", fit.scenarios,
             fmt::join(fit.families, ", "), fit.pairs, fmt::join(fit.prior, ", "));
  fmt::print("neighbours share their level in {:.1f} % of pairs; log-likelihood per pair {:.4f} nats (λ = 0: "
             "{:.4f})\n",
             100 * fit.same_level, fit.log_likelihood, fit.independent_log_likelihood);
}

} // namespace

void add_fit_command(CLI::App& app) {
  auto* fit = app.add_subcommand("fit", "Fit a planner's model on generated families");
  fit->require_subcommand(1);
  auto options = std::make_shared<FitSpatialOptions>();
  auto* spatial = fit->add_subcommand(
      "spatial", "The coupling λ of the spatial planners' spreading beliefs, by maximum likelihood on the "
                 "neighbouring vertices' levels of every scenario of the families (nothing is simulated)");
  spatial->add_option("families", options->families, "family TOML files (never those the planner is scored on)")
      ->required();
  spatial->add_option("--dataset", options->dataset, "dataset file (default: dataset.h5 in the cache)");
  spatial->add_flag("--json", options->json, "one JSON object with every figure at full precision");
  spatial->callback([options] { fit_spatial(*options); });
}

} // namespace hazsim::cli
