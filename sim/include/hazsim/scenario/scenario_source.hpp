#pragma once
//! \file scenario_source.hpp
//! A scenario file with its `extends` chain resolved into one TOML table, before any key is
//! checked (scenario.hpp checks them). `extends = "base.toml"` (relative to the extending file)
//! makes the scenario the base file's with this file's keys over it:
//!   - a top-level key replaces the base's (values and arrays alike: `taus`, `start`, …);
//!   - a table in both files (`[map]`, `[fusion]`) merges key by key, by the same rules;
//!   - an array of tables (`[[planners]]`, `[[segments]]`, `[[map.vertices]]`, …) replaces the
//!     base's as a whole;
//!   - `[[add_planners]]` tables are appended to the planners the file has otherwise (its own
//!     `[[planners]]`, else its base's): adding one planner needs no copy of the others;
//!   - `name` is not inherited: it names this file's results (default: this file's name).
//! A base may extend another; a cycle is refused naming the files. Every node keeps the file and
//! line it was written at (toml++'s source regions survive the merge), so a problem in a base's key
//! names the base file and its line, one in the extending file's key names that file.

#include <toml++/toml.h>

#include <filesystem>
#include <string>
#include <vector>

namespace hazsim {

struct ScenarioSource {
  std::filesystem::path file; //!< the file named (the first of `chain`)
  toml::table table;          //!< the merged keys; without `extends` and `add_planners`
  //! What the results record (`@scenario_text`; its SHA-256 is in the sweep's inputs key): the
  //! file's content when it extends nothing; otherwise the merged scenario as TOML, after comment
  //! lines naming every file of the chain with its SHA-256, with `name` written out and relative
  //! map paths made relative to this file's directory — saved beside the file, it sweeps to the
  //! same scenario. Any change of any file of the chain changes it.
  std::string text;
  std::vector<std::filesystem::path> chain; //!< the file, the file it extends, … (one entry without `extends`)
};

//! Reads `file` and every file it extends. InputError for a syntax error (naming the file and
//! line), an `extends` that is not a string, names no readable file, or closes a cycle.
ScenarioSource read_scenario_source(const std::filesystem::path& file);

//! The same with `text` as the content of `file`; the files it extends are read from disk (no I/O
//! without `extends`).
ScenarioSource scenario_source(const std::string& text, const std::filesystem::path& file);

} // namespace hazsim
