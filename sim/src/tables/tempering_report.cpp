#include "hazsim/tables/tempering_report.hpp"

namespace hazsim {

ExportTable tempering_table(const FusionTempering& tempering) {
  const auto& rows = tempering.rows;
  const auto row_of = [&rows](std::size_t r) -> const TemperedWords& { return rows[r]; };
  const TemperingSettings& settings = tempering.settings;
  ExportTable table{"tempering", rows.size(), {}, {"words"}};
  table.columns = {
      integer_column("words", [row_of](std::size_t r) { return row_of(r).words; }).titled("k"),
      real_column("alpha", [row_of](std::size_t r) { return row_of(r).alpha; }).titled("α_k").shown(fixed(4)),
      integer_column("images", [row_of](std::size_t r) { return static_cast<std::int64_t>(row_of(r).images); }),
      real_column("log_loss", [row_of](std::size_t r) { return row_of(r).log_loss; })
          .titled("log-loss at α_k")
          .shown(fixed(5)),
      real_column("log_loss_at_one", [row_of](std::size_t r) { return row_of(r).log_loss_at_one; })
          .titled("at α = 1")
          .shown(fixed(5)),
      real_column("gain", [row_of](std::size_t r) { return row_of(r).log_loss_at_one - row_of(r).log_loss; })
          .shown(fixed(5)),
      text_column("bound", [row_of, settings](std::size_t r) {
        const double alpha = row_of(r).alpha;
        const bool at_end = alpha <= settings.alpha_min * 1.001 || alpha >= settings.alpha_max * 0.999;
        return std::string(at_end ? "at the interval's end" : "");
      }).titled(""),
  };
  return table;
}

} // namespace hazsim
