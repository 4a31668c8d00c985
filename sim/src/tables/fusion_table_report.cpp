#include "hazsim/tables/fusion_table_report.hpp"

#include "hazsim/core/hash.hpp"
#include "hazsim/core/library_fingerprint.hpp"
#include "hazsim/core/version.hpp"
#include "hazsim/data/dataset.hpp"
#include "hazsim/tables/fusion_table_file.hpp"
#include "hazsim/tables/paper_tables.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

namespace hazsim {
namespace {

bool is_surrogate(const CacheSources& sources) { return sources.vision_source == "surrogate"; }

std::string prior_text(const DangerPmf& prior) {
  const bool uniform = std::all_of(prior.begin(), prior.end(), [&](double p) { return std::abs(p - 0.2) < 1e-12; });
  return uniform ? "uniform" : fmt::format("{:.4g}", fmt::join(prior, ", "));
}

std::string tempering_caption(const FusionTable& table, const CacheSources& sources) {
  if (table.settings.tempered_alpha.empty()) {
    return sources.tempering_note.empty() ? "" : fmt::format("tempered: no VLt rows — {}\n", sources.tempering_note);
  }
  return fmt::format("tempered: VLt-m = MAP of l_V · (Π l_L)^α_n · prior, n = words said, α from {} (K-fold on "
                     "train+val)\n",
                     sources.tempering_file);
}

std::string caption(const FusionTable& table, const CacheSources& sources) {
  return fmt::format(
      "Table III (measured): danger of the {} test images; mean ± sd over R = {} draws of words (seed {})\n"
      "vision:   {}{}\n          {}\n"
      "language: {} (trained on {}); usable words: single-word keywords with a prediction\n"
      "fusion:   MAP of l_V · Π l_L · prior, prior {}, likelihood floor {:g}\n",
      table.images, table.settings.repeats, table.settings.seed, sources.vision_label,
      is_surrogate(sources) ? " — a SURROGATE, not a real CNN" : "", sources.vision_detail, sources.language_model,
      sources.language_trained_on, prior_text(table.settings.fusion.prior), table.settings.fusion.likelihood_floor) +
      tempering_caption(table, sources);
}

std::string paper_cells(const FusionTableRow& row, std::string_view missing) {
  const auto paper = find_paper_table_three_row(row.modality);
  if (!paper) {
    return fmt::format("{:>6} {:>6} {:>8}", missing, missing, missing);
  }
  return fmt::format("{:6.1f} {:6.2f} {:8.1f}", paper->top1_percent, paper->rmse, paper->off_by_one_percent);
}

} // namespace

std::string fusion_table_text(const FusionTable& table, const CacheSources& sources) {
  std::string text = caption(table, sources) + "\n";
  text += fmt::format("{:<10} {:^41}   {:^22}   {}\n", "", fmt::format("measured, mean ± sd over {} draws", table.settings.repeats),
                      "paper (Table III)", "images with");
  text += fmt::format("{:<10} {:>13} {:>13} {:>13}   {:>6} {:>6} {:>8}   {}\n", "modality", "top-1 %", "RMSE",
                      "off-by-1 %", "top-1", "RMSE", "off-by-1", "< m words");
  for (const FusionTableRow& row : table.rows) {
    text += fmt::format("{:<10} {:6.1f} ± {:4.1f} {:6.2f} ± {:4.2f} {:6.1f} ± {:4.1f}   {}   {}{}\n", row.modality,
                        100 * row.mean.top1, 100 * row.sd.top1, row.mean.rmse, row.sd.rmse, 100 * row.mean.off_by_one,
                        100 * row.sd.off_by_one, paper_cells(row, "—"),
                        row.modality == "vision" ? std::string("") : std::to_string(row.images_short_of_words),
                        row.modality.starts_with("VLt-") ? fmt::format("   α = {:.3f}", row.alpha) : "");
  }
  text += fmt::format(
      "\nvision and language score y_V and y_L themselves (language: one word per image, against the image's D̃; the "
      "paper's\nlanguage row repeats its Table II, words against their annotator's rating); VL-m scores the fused MAP.\n"
      "vision-only MAP differs from y_V on {} of {} images; one-word MAP differs from y_L on {:.1f} % of draws.\n",
      table.vision_map_differs, table.images, 100 * table.language_map_differs);
  return text;
}

std::string fusion_table_csv(const FusionTable& table, const CacheSources& sources) {
  // The seven columns, then where the vision estimates came from: every row is derived
  // from them, and a surrogate must be named wherever its outputs appear.
  std::string csv = "modality,top1_mean,top1_sd,rmse_mean,rmse_sd,off1_mean,off1_sd,vision_source\n";
  for (const FusionTableRow& row : table.rows) {
    csv += fmt::format("{},{:.4f},{:.4f},{:.5f},{:.5f},{:.4f},{:.4f},{}\n", row.modality, 100 * row.mean.top1,
                       100 * row.sd.top1, row.mean.rmse, row.sd.rmse, 100 * row.mean.off_by_one,
                       100 * row.sd.off_by_one, sources.vision_source);
  }
  return csv;
}

std::string fusion_table_markdown(const FusionTable& table, const CacheSources& sources) {
  std::string md = fmt::format("# Table III (measured){}\n\n", is_surrogate(sources) ? " — vision from a SURROGATE CNN" : "");
  md += "```\n" + caption(table, sources) + "```\n\n";
  md += "| modality | top-1 % | RMSE | off-by-1 % | paper top-1 | paper RMSE | paper off-by-1 | images with < m words |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const FusionTableRow& row : table.rows) {
    const auto paper = find_paper_table_three_row(row.modality);
    md += fmt::format("| {} | {:.1f} ± {:.1f} | {:.2f} ± {:.2f} | {:.1f} ± {:.1f} | {} | {} | {} | {} |\n", row.modality,
                      100 * row.mean.top1, 100 * row.sd.top1, row.mean.rmse, row.sd.rmse, 100 * row.mean.off_by_one,
                      100 * row.sd.off_by_one, paper ? fmt::format("{:.1f}", paper->top1_percent) : "—",
                      paper ? fmt::format("{:.2f}", paper->rmse) : "—",
                      paper ? fmt::format("{:.1f}", paper->off_by_one_percent) : "—",
                      row.modality == "vision" ? std::string("") : std::to_string(row.images_short_of_words));
  }
  return md;
}

Provenance fusion_table_provenance(const Dataset& dataset, const VisionCache& vision, const LanguageCache& language,
                                   const FusionTableSettings& settings) {
  const std::string inputs =
      fmt::format("{} {}\nlibrary {}\nvision {}\nlanguage {}\nrepeats {}\nseed {}\nmax_words {}\nprior {:.17g}\n"
                  "floor {:.17g}\n",
                  kFusionTableFiletype, kFusionTableVersion, library_fingerprint(), vision.provenance.inputs_key,
                  language.provenance.inputs_key, settings.repeats, settings.seed, settings.max_words,
                  fmt::join(settings.fusion.prior, ","), settings.fusion.likelihood_floor) +
      // Without VLt rows the key is what it always was.
      (settings.tempered_alpha.empty() ? std::string()
                                       : fmt::format("tempered_alpha {:.17g}\n", fmt::join(settings.tempered_alpha, ",")));
  return Provenance{dataset.source_sha256(), language.provenance.embeddings_sha256,
                    std::string(build_info().git_revision), sha256_bytes(inputs)};
}

} // namespace hazsim
