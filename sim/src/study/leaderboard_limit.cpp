// The planning limit of a leaderboard set (study/leaderboard_limit.hpp): each member's optima,
// solved or reused, and the table of every cell.

#include "hazsim/study/leaderboard_limit.hpp"

#include "hazsim/core/parallel_tasks.hpp"
#include "hazsim/io/table.hpp"
#include "hazsim/io/table_csv.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/sensing/modality.hpp"
#include "hazsim/solve/mission_solver.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>

namespace hazsim {
namespace fs = std::filesystem;

const LimitCell* MemberLimit::cell(std::string_view modality, int tau) const {
  const auto found = std::find_if(cells.begin(), cells.end(),
                                  [&](const LimitCell& c) { return c.modality == modality && c.tau == tau; });
  return found == cells.end() ? nullptr : &*found;
}

std::optional<double> MemberLimit::optimum(std::string_view modality, int tau) const {
  const LimitCell* found = cell(modality, tau);
  return found ? found->success : std::nullopt;
}

namespace {

LimitCell solve_cell(const Experiment& experiment, const std::string& modality, int tau, std::uint64_t max_states) {
  LimitCell cell{modality, tau, std::nullopt, 0, 0, {}};
  const auto started = std::chrono::steady_clock::now();
  try {
    const SolveResult result = solve_mission(experiment, *parse_modality(modality), tau, SolveOptions{max_states});
    cell.success = result.success;
    cell.states = result.states;
  } catch (const SolverLimitError& error) {
    cell.refusal = error.what();
  }
  cell.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return cell;
}

nlohmann::ordered_json to_json(const std::string& inputs_key, std::uint64_t max_states, const MemberLimit& limit) {
  nlohmann::ordered_json cells = nlohmann::ordered_json::array();
  for (const LimitCell& cell : limit.cells) {
    cells.push_back({{"modality", cell.modality},
                     {"tau", cell.tau},
                     {"success", cell.success ? nlohmann::ordered_json(*cell.success) : nlohmann::ordered_json()},
                     {"states", cell.states},
                     {"seconds", cell.seconds},
                     {"refusal", cell.refusal}});
  }
  return {{"inputs_key", inputs_key}, {"max_states", max_states}, {"cells", cells}};
}

// The cached optima when they were solved from the same inputs with the same limit; any file that
// is not that (older, edited, truncated) is solved again rather than trusted.
std::optional<MemberLimit> cached(const fs::path& file, const std::string& inputs_key, std::uint64_t max_states) {
  if (!fs::exists(file)) {
    return std::nullopt;
  }
  const nlohmann::json document = nlohmann::json::parse(read_file(file), nullptr, false);
  if (!document.is_object() || document.value("inputs_key", "") != inputs_key ||
      document.value("max_states", std::uint64_t{0}) != max_states || !document.contains("cells")) {
    return std::nullopt;
  }
  MemberLimit limit;
  try {
    for (const nlohmann::json& cell : document.at("cells")) {
      LimitCell read{cell.at("modality").get<std::string>(), cell.at("tau").get<int>(), std::nullopt,
                     cell.at("states").get<std::uint64_t>(), cell.at("seconds").get<double>(),
                     cell.at("refusal").get<std::string>()};
      if (!cell.at("success").is_null()) {
        read.success = cell.at("success").get<double>();
      }
      limit.cells.push_back(std::move(read));
    }
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
  return limit;
}

bool covers(const MemberLimit& limit, const std::vector<std::string>& modalities, const std::vector<int>& taus) {
  for (const std::string& modality : modalities) {
    for (int tau : taus) {
      if (limit.cell(modality, tau) == nullptr) {
        return false;
      }
    }
  }
  return true;
}

void write_limit_csv(const std::vector<StudyMember>& members, const std::vector<MemberLimit>& limits,
                     const fs::path& file) {
  struct Line {
    const StudyMember* member;
    const LimitCell* cell;
  };
  std::vector<Line> lines;
  for (std::size_t m = 0; m < members.size(); ++m) {
    for (const LimitCell& cell : limits[m].cells) {
      lines.push_back({&members[m], &cell});
    }
  }
  const auto at = [&lines](std::size_t r) -> const Line& { return lines[r]; };
  ExportTable table{"limit", lines.size(), {}, {"scenario", "modality", "tau"}};
  table.columns = {
      text_column("scenario", [at](std::size_t r) { return at(r).member->summary; }),
      text_column("modality", [at](std::size_t r) { return at(r).cell->modality; }),
      integer_column("tau", [at](std::size_t r) { return at(r).cell->tau; }),
      optional_real_column("success", [at](std::size_t r) { return at(r).cell->success; }),
      integer_column("states", [at](std::size_t r) { return static_cast<std::int64_t>(at(r).cell->states); }),
      real_column("seconds", [at](std::size_t r) { return at(r).cell->seconds; }),
      text_column("refusal", [at](std::size_t r) { return at(r).cell->refusal; }),
  };
  write_file_atomically(file, table_csv(table));
}

} // namespace

std::vector<MemberLimit> solve_set_limit(const std::vector<StudyMember>& members,
                                         const std::vector<std::string>& modalities, const std::vector<int>& taus,
                                         std::uint64_t max_states, const fs::path& directory,
                                         const ExperimentFiles& files, const PlannerRegistry& registry) {
  std::vector<MemberLimit> limits;
  for (const StudyMember& member : members) {
    const auto loaded = load_experiment(member.scenario_file, files, registry, {.records = RecordsMode::none});
    const Experiment& experiment = *loaded->experiment;
    const std::string inputs_key = sweep_inputs_key(experiment);
    const fs::path file = directory / (member.number + ".json");
    if (std::optional<MemberLimit> reused = cached(file, inputs_key, max_states);
        reused && covers(*reused, modalities, taus)) {
      limits.push_back(std::move(*reused));
      continue;
    }
    MemberLimit limit;
    limit.cells.resize(modalities.size() * taus.size());
    run_tasks(limit.cells.size(), [&](std::size_t i) {
      limit.cells[i] = solve_cell(experiment, modalities[i / taus.size()], taus[i % taus.size()], max_states);
    });
    write_file_atomically(file, to_json(inputs_key, max_states, limit).dump(1) + "\n");
    limits.push_back(std::move(limit));
  }
  write_limit_csv(members, limits, fs::path(directory.string() + ".csv"));
  return limits;
}

} // namespace hazsim
