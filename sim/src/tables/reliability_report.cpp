#include "hazsim/tables/reliability_report.hpp"

#include "hazsim/core/hash.hpp"
#include "hazsim/core/version.hpp"
#include "hazsim/io/atomic_file.hpp"
#include "hazsim/io/h5.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>


namespace hazsim {
namespace {

bool is_surrogate(const CacheSources& sources) { return sources.vision_source == "surrogate"; }

std::string tau_name(int tau) { return tau == 0 ? "all" : std::to_string(tau); }

// The rows of one modality, in table order (its τ, then pooled).
std::vector<std::vector<const ReliabilityRow*>> by_modality(const ReliabilityTable& table) {
  std::vector<std::vector<const ReliabilityRow*>> groups;
  for (const ReliabilityRow& row : table.rows) {
    if (groups.empty() || groups.back().front()->modality != row.modality) {
      groups.emplace_back();
    }
    groups.back().push_back(&row);
  }
  return groups;
}

} // namespace

std::string reliability_text(const ReliabilityTable& table, const CacheSources& sources) {
  const ReliabilitySettings& settings = table.settings;
  std::string text = fmt::format(
      "Reliability of the estimated survival ŝ = Σ_(d≤τ) b(d) on the {} test images × {} draws (seed {})\n"
      "vision:   {}{}\nlanguage: {}\nfusion:   prior {}, likelihood floor {:g}; outcome o ~ Bernoulli(P_true(D ≤ τ)) "
      "as a mission draws it\n",
      table.images, settings.draws, settings.seed, sources.vision_label,
      is_surrogate(sources) ? " — a SURROGATE, not a real CNN" : "", sources.language_model, settings.prior_name,
      settings.fusion.likelihood_floor);
  if (!sources.tempering_file.empty()) {
    text += fmt::format("tempered: VLt-k raises the words' likelihood to α_k from {}\n", sources.tempering_file);
  } else if (!sources.tempering_note.empty()) {
    text += fmt::format("tempered: no VLt rows — {}\n", sources.tempering_note);
  }
  if (!table.untempered_words.empty()) {
    text += fmt::format("          no α fitted for k = {}: no VLt row for them\n", fmt::join(table.untempered_words, ", "));
  }
  if (table.images_short_of_words > 0) {
    text += fmt::format("{} images have fewer usable words than the largest k and say all they have\n",
                        table.images_short_of_words);
  }
  const auto groups = by_modality(table);
  std::string header = fmt::format("\n{:<10} {:>6} ", "", "");
  std::string columns = fmt::format("{:<10} {:>6} ", "modality", "α");
  for (const ReliabilityRow* row : groups.front()) {
    header += fmt::format(" {:^15}", row->tau == 0 ? "pooled" : "τ = " + tau_name(row->tau));
    columns += fmt::format(" {:>7} {:>7}", "Brier", "ECE");
  }
  text += header + "\n" + columns + "\n";
  for (const auto& group : groups) {
    const ReliabilityRow& first = *group.front();
    text += fmt::format("{:<10} {:>6}", first.modality,
                        first.modality.starts_with("VLt-") ? fmt::format("{:.3f}", first.alpha) : "");
    for (const ReliabilityRow* row : group) {
      text += fmt::format("  {:7.4f} {:7.4f}", row->calibration.brier, row->calibration.ece);
    }
    text += "\n";
  }
  text += fmt::format("\n{:<10}", "mean ŝ");
  for (const ReliabilityRow* row : groups.front()) {
    text += fmt::format(" {:>8}", row->tau == 0 ? "pooled" : "τ = " + tau_name(row->tau));
  }
  text += "\n";
  for (const auto& group : groups) {
    text += fmt::format("{:<10}", group.front()->modality);
    for (const ReliabilityRow* row : group) {
      text += fmt::format(" {:8.4f}", row->calibration.mean_estimate);
    }
    text += "\n";
  }
  text += fmt::format("{:<10}", "mean o");
  for (const ReliabilityRow* row : groups.front()) {
    text += fmt::format(" {:8.4f}", row->calibration.mean_outcome);
  }
  text += fmt::format("\n{:<10}", "P_true");
  for (const ReliabilityRow* row : groups.front()) {
    text += fmt::format(" {:8.4f}", row->mean_true);
  }
  text += fmt::format("\nBrier = mean (ŝ − o)²; ECE over {} equal-width bins of ŝ: Σ_b (n_b/N) |mean ŝ_b − mean o_b|; "
                      "n = {} per τ\n",
                      settings.bins, groups.front().front()->calibration.count);
  return text;
}

std::string reliability_csv(const ReliabilityTable& table, const CacheSources& sources) {
  std::string csv = "modality,words,alpha,tau,n,brier,ece,mean_estimate,mean_outcome,mean_true,vision_source\n";
  for (const ReliabilityRow& row : table.rows) {
    const CalibrationSummary& c = row.calibration;
    csv += fmt::format("{},{},{:.6f},{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{}\n", row.modality, row.words, row.alpha,
                       tau_name(row.tau), c.count, c.brier, c.ece, c.mean_estimate, c.mean_outcome, row.mean_true,
                       sources.vision_source);
  }
  return csv;
}

Provenance reliability_provenance(const std::string& dataset_sha256, const std::string& embeddings_sha256,
                                  const std::string& vision_inputs_key, const std::string& language_inputs_key,
                                  const ReliabilitySettings& settings) {
  const std::string inputs = fmt::format(
      "{} {}\nvision {}\nlanguage {}\nwords {}\ntaus {}\ndraws {}\nseed {}\nbins {}\nprior {:.17g}\nfloor {:.17g}\n"
      "tempered_alpha {:.17g}\n",
      kReliabilityFiletype, kReliabilityVersion, vision_inputs_key, language_inputs_key, fmt::join(settings.words, ","),
      fmt::join(settings.taus, ","), settings.draws, settings.seed, settings.bins, fmt::join(settings.fusion.prior, ","),
      settings.fusion.likelihood_floor, fmt::join(settings.tempered_alpha, ","));
  return Provenance{dataset_sha256, embeddings_sha256, std::string(build_info().git_revision), sha256_bytes(inputs)};
}

void save_reliability(const std::filesystem::path& path, const ReliabilityTable& table,
                      const CacheSources& sources, const Provenance& provenance) {
  const auto rows = static_cast<hsize_t>(table.rows.size());
  const auto bins = static_cast<hsize_t>(table.settings.bins);
  std::vector<std::string> modality;
  std::vector<std::int32_t> words, tau;
  std::vector<std::int64_t> count, bin_count;
  std::vector<double> alpha, brier, ece, mean_estimate, mean_outcome, mean_true, bin_estimate, bin_outcome, edges;
  for (const ReliabilityRow& row : table.rows) {
    const CalibrationSummary& c = row.calibration;
    modality.push_back(row.modality);
    words.push_back(row.words);
    tau.push_back(row.tau);
    alpha.push_back(row.alpha);
    count.push_back(static_cast<std::int64_t>(c.count));
    brier.push_back(c.brier);
    ece.push_back(c.ece);
    mean_estimate.push_back(c.mean_estimate);
    mean_outcome.push_back(c.mean_outcome);
    mean_true.push_back(row.mean_true);
    for (const CalibrationBin& bin : c.bins) {
      bin_count.push_back(static_cast<std::int64_t>(bin.count));
      bin_estimate.push_back(bin.mean_estimate);
      bin_outcome.push_back(bin.mean_outcome);
    }
  }
  for (const CalibrationBin& bin : table.rows.front().calibration.bins) {
    edges.push_back(bin.low);
  }
  edges.push_back(1.0);
  AtomicFile output(path);
  {
    const h5::Node file = h5::Node::create_file(output.temporary_path());
    h5::stamp_layout(file, kReliabilityFiletype, kReliabilityVersion);
    write_provenance(file, provenance);
    file.set_attribute("images", static_cast<std::int64_t>(table.images));
    file.set_attribute("draws", static_cast<std::int64_t>(table.settings.draws));
    file.set_attribute("seed", static_cast<std::int64_t>(table.settings.seed));
    file.set_attribute("bins", static_cast<std::int64_t>(table.settings.bins));
    file.set_attribute("likelihood_floor", table.settings.fusion.likelihood_floor);
    file.set_attribute("prior_name", table.settings.prior_name);
    write_cache_sources(file, sources);
    const DangerPmf& prior = table.settings.fusion.prior;
    file.write("prior", std::vector<double>(prior.begin(), prior.end()));
    file.write_strings("modality", modality);
    file.write("words", words);
    file.write("alpha", alpha);
    file.write("tau", tau);
    file.write("n", count);
    file.write("brier", brier);
    file.write("ece", ece);
    file.write("mean_estimate", mean_estimate);
    file.write("mean_outcome", mean_outcome);
    file.write("mean_true", mean_true);
    file.write("bin_edges", edges);
    file.write("bin_count", bin_count, {rows, bins});
    file.write("bin_mean_estimate", bin_estimate, {rows, bins});
    file.write("bin_mean_outcome", bin_outcome, {rows, bins});
  }
  output.commit();
}

} // namespace hazsim
