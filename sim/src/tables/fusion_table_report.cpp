#include "hazsim/tables/fusion_table_report.hpp"

#include "hazsim/core/hash.hpp"
#include "hazsim/core/library_fingerprint.hpp"
#include "hazsim/core/version.hpp"
#include "hazsim/data/dataset.hpp"
#include "hazsim/tables/fusion_table_file.hpp"
#include "hazsim/tables/paper_tables.hpp"
#include "hazsim/io/table_csv.hpp"
#include "hazsim/io/table_text.hpp"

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

// The paper's Table III number of a row, when the paper has that row.
std::optional<double> paper_value(const FusionTableRow& row, double PaperMetrics::*field) {
  const auto paper = find_paper_table_three_row(row.modality);
  return paper ? std::optional<double>((*paper).*field) : std::nullopt;
}

} // namespace

ExportTable fusion_table_export(const FusionTable& table, const CacheSources& sources) {
  const auto& rows = table.rows;
  const auto row_of = [&rows](std::size_t r) -> const FusionTableRow& { return rows[r]; };
  ExportTable result{"fusion_table", rows.size(), {}, {"modality"}};
  result.columns = {
      text_column("modality", [row_of](std::size_t r) { return row_of(r).modality; }),
      integer_column("words", [row_of](std::size_t r) { return row_of(r).words; }).for_machines_only(),
      real_column("alpha", [row_of](std::size_t r) { return row_of(r).alpha; }).titled("α").shown(fixed(3)),
      real_column("top1_mean", [row_of](std::size_t r) { return 100 * row_of(r).mean.top1; })
          .titled("top-1 %")
          .shown(fixed(1)),
      real_column("top1_sd", [row_of](std::size_t r) { return 100 * row_of(r).sd.top1; }).titled("±").shown(fixed(1)),
      real_column("rmse_mean", [row_of](std::size_t r) { return row_of(r).mean.rmse; }).titled("RMSE").shown(fixed(2)),
      real_column("rmse_sd", [row_of](std::size_t r) { return row_of(r).sd.rmse; }).titled("±").shown(fixed(2)),
      real_column("off1_mean", [row_of](std::size_t r) { return 100 * row_of(r).mean.off_by_one; })
          .titled("off-by-1 %")
          .shown(fixed(1)),
      real_column("off1_sd", [row_of](std::size_t r) { return 100 * row_of(r).sd.off_by_one; })
          .titled("±")
          .shown(fixed(1)),
      optional_real_column("paper_top1", [row_of](std::size_t r) { return paper_value(row_of(r), &PaperMetrics::top1_percent); })
          .titled("paper top-1")
          .shown(fixed(1)),
      optional_real_column("paper_rmse", [row_of](std::size_t r) { return paper_value(row_of(r), &PaperMetrics::rmse); })
          .titled("paper RMSE")
          .shown(fixed(2)),
      optional_real_column("paper_off1",
                           [row_of](std::size_t r) { return paper_value(row_of(r), &PaperMetrics::off_by_one_percent); })
          .titled("paper off-by-1")
          .shown(fixed(1)),
      optional_integer_column("images_short_of_words",
                              [row_of](std::size_t r) {
                                return row_of(r).modality == "vision"
                                           ? std::nullopt
                                           : std::optional(static_cast<std::int64_t>(row_of(r).images_short_of_words));
                              })
          .titled("images with < m words"),
      // Every row is derived from the vision estimates, and a surrogate is named wherever its
      // outputs appear.
      text_column("vision_source", [vision = sources.vision_source](std::size_t) { return vision; }).for_machines_only(),
  };
  return result;
}

std::string fusion_table_text(const FusionTable& table, const CacheSources& sources) {
  return caption(table, sources) +
         fmt::format("measured: mean ± sd over {} draws of words; paper: Table III\n\n", table.settings.repeats) +
         table_text(fusion_table_export(table, sources)) +
         fmt::format(
             "\nvision and language score y_V and y_L themselves (language: one word per image, against the image's "
             "D̃; the paper's\nlanguage row repeats its Table II, words against their annotator's rating); VL-m scores "
             "the fused MAP.\nvision-only MAP differs from y_V on {} of {} images; one-word MAP differs from y_L on "
             "{:.1f} % of draws.\n",
             table.vision_map_differs, table.images, 100 * table.language_map_differs);
}

std::string fusion_table_csv(const FusionTable& table, const CacheSources& sources) {
  return table_csv(fusion_table_export(table, sources));
}

std::string fusion_table_markdown(const FusionTable& table, const CacheSources& sources) {
  return fmt::format("# Table III (measured){}\n\n", is_surrogate(sources) ? " — vision from a SURROGATE CNN" : "") +
         "```\n" + caption(table, sources) + "```\n\n" + table_markdown(fusion_table_export(table, sources));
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
