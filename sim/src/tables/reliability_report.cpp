#include "hazsim/tables/reliability_report.hpp"

#include "hazsim/fusion/fusion_settings_io.hpp"
#include "hazsim/core/hash.hpp"
#include "hazsim/core/version.hpp"
#include "hazsim/io/atomic_file.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/io/table_csv.hpp"
#include "hazsim/io/table_text.hpp"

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

using Groups = std::vector<std::vector<const ReliabilityRow*>>;

std::string tau_heading(int tau) { return tau == 0 ? "pooled" : "τ = " + tau_name(tau); }

// Brier and ECE of every modality at every τ and pooled: one row per modality.
ExportTable scores_by_tau(const Groups& groups) {
  ExportTable table{"reliability_scores", groups.size(), {}, {"modality"}};
  table.columns.push_back(text_column("modality", [&groups](std::size_t r) { return groups[r].front()->modality; }));
  table.columns.push_back(optional_real_column("alpha", [&groups](std::size_t r) {
                            const ReliabilityRow& first = *groups[r].front();
                            return first.modality.starts_with("VLt-") ? std::optional(first.alpha) : std::nullopt;
                          })
                              .titled("α")
                              .shown(fixed(3)));
  for (std::size_t k = 0; k < groups.front().size(); ++k) {
    const std::string at = tau_heading(groups.front()[k]->tau);
    table.columns.push_back(real_column(fmt::format("brier_{}", k), [&groups, k](std::size_t r) {
                              return groups[r][k]->calibration.brier;
                            })
                                .titled("Brier " + at)
                                .shown(fixed(4)));
    table.columns.push_back(real_column(fmt::format("ece_{}", k), [&groups, k](std::size_t r) {
                              return groups[r][k]->calibration.ece;
                            })
                                .titled("ECE " + at)
                                .shown(fixed(4)));
  }
  return table;
}

// Mean ŝ of every modality at every τ, then the mean outcome and the mean true survival (the same
// for every modality: they are the images').
ExportTable means_by_tau(const Groups& groups) {
  const std::size_t modalities = groups.size();
  ExportTable table{"reliability_means", modalities + 2, {}, {"row"}};
  table.columns.push_back(text_column("row", [&groups, modalities](std::size_t r) {
                            return r < modalities ? groups[r].front()->modality : r == modalities ? "mean o" : "P_true";
                          }).titled("mean ŝ"));
  for (std::size_t k = 0; k < groups.front().size(); ++k) {
    table.columns.push_back(real_column(fmt::format("at_{}", k), [&groups, k, modalities](std::size_t r) {
                              if (r < modalities) {
                                return groups[r][k]->calibration.mean_estimate;
                              }
                              const ReliabilityRow& first = *groups.front()[k];
                              return r == modalities ? first.calibration.mean_outcome : first.mean_true;
                            })
                                .titled(tau_heading(groups.front()[k]->tau))
                                .shown(fixed(4)));
  }
  return table;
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
  text += '\n'; // (appended piece by piece: GCC 12 warns falsely of an overlapping copy in "\n" + …)
  text += table_text(scores_by_tau(groups));
  text += '\n';
  text += table_text(means_by_tau(groups));
  text += fmt::format("Brier = mean (ŝ − o)²; ECE over {} equal-width bins of ŝ: Σ_b (n_b/N) |mean ŝ_b − mean o_b|; "
                      "n = {} per τ\n",
                      settings.bins, groups.front().front()->calibration.count);
  return text;
}

ExportTable reliability_export(const ReliabilityTable& table, const CacheSources& sources) {
  const auto row_of = [&table](std::size_t r) -> const ReliabilityRow& { return table.rows[r]; };
  ExportTable result{"reliability", table.rows.size(), {}, {"modality", "tau"}};
  result.columns = {
      text_column("modality", [row_of](std::size_t r) { return row_of(r).modality; }),
      integer_column("words", [row_of](std::size_t r) { return row_of(r).words; }),
      real_column("alpha", [row_of](std::size_t r) { return row_of(r).alpha; }).titled("α").shown(fixed(3)),
      text_column("tau", [row_of](std::size_t r) { return tau_name(row_of(r).tau); }).titled("τ"),
      integer_column("n", [row_of](std::size_t r) { return static_cast<std::int64_t>(row_of(r).calibration.count); }),
      real_column("brier", [row_of](std::size_t r) { return row_of(r).calibration.brier; }).titled("Brier").shown(fixed(4)),
      real_column("ece", [row_of](std::size_t r) { return row_of(r).calibration.ece; }).titled("ECE").shown(fixed(4)),
      real_column("mean_estimate", [row_of](std::size_t r) { return row_of(r).calibration.mean_estimate; })
          .titled("mean ŝ")
          .shown(fixed(4)),
      real_column("mean_outcome", [row_of](std::size_t r) { return row_of(r).calibration.mean_outcome; })
          .titled("mean o")
          .shown(fixed(4)),
      real_column("mean_true", [row_of](std::size_t r) { return row_of(r).mean_true; }).titled("P_true").shown(fixed(4)),
      text_column("vision_source", [vision = sources.vision_source](std::size_t) { return vision; }).for_machines_only(),
  };
  return result;
}

std::string reliability_csv(const ReliabilityTable& table, const CacheSources& sources) {
  return table_csv(reliability_export(table, sources));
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
    file.set_attribute("prior_name", table.settings.prior_name);
    write_cache_sources(file, sources);
    write_fusion_settings(file, table.settings.fusion);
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
