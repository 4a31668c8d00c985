#pragma once
//! \file reproduction_table.hpp
//! "Reproducing the paper": the paper's planning claims beside what hazsim measures, one column per
//! experiment — a single sweep (its `results.h5`) or a study (its directory: the members of variant
//! `base`). Each claim is judged with paired tests (paper_claims.hpp): a sweep column counts the τ
//! values that support or contradict it, a study column the shares over scenario × τ; the
//! headline row is VL-10's gain over the shortest-path baseline (the paper: +19 points).

#include "hazsim/io/table.hpp"
#include "hazsim/scenario/cell_reference.hpp"
#include "hazsim/study/sweep_outcomes.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

//! One column: a name and the sweeps it stands for.
struct ReproductionColumn {
  std::string name;
  bool study = false; //!< several scenarios (shares) rather than one (counts of τ)
  std::vector<SweepOutcomes> sweeps;
};

//! A column from a path: a `results.h5`, a sweep's directory holding one, or a study's directory
//! (its `family.toml` says which sweeps are the base variant's). InputError when it is none.
ReproductionColumn reproduction_column(const std::string& name, const std::filesystem::path& path);

//! Whose claims and gains the table gives: the paper's planner against each sweep's own baseline
//! by default; any planner label, and any planner/modality pair as the reference of the gains
//! (paired run by run at each τ).
struct ClaimsSubject {
  std::string planner = "risk-aware";
  std::optional<CellReference> reference;
  //! "LABEL/MODALITY" as a reference; UsageError naming `option` otherwise.
  static CellReference parse_reference(const std::string& text, std::string_view option);
};

//! UsageError naming `option` when no sweep of the columns has a cell of `label` (and `modality`,
//! when given): a misspelt name would otherwise give a table of dashes.
void check_cells_exist(const std::vector<ReproductionColumn>& columns, std::string_view label,
                       std::string_view modality, std::string_view option);

//! The table, declared once (io/table.hpp): one row per claim or gain, the paper's number, then
//! one text column per scenario or study (the columns must outlive the table).
ExportTable reproduction_table(const std::vector<ReproductionColumn>& columns, const ClaimsSubject& subject = {});
//! The table as Markdown, with a line saying how every cell was obtained.
std::string reproduction_table_markdown(const std::vector<ReproductionColumn>& columns,
                                        const ClaimsSubject& subject = {});

} // namespace hazsim
