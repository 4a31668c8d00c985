#pragma once
//! \file generated_scenario.hpp
//! A family's scenario as a TOML file of its own (`<study>/scenarios/NNN[-variant].toml`): the base
//! scenario's text with the generated hazards as its `[[segments]]`, the family's name, runs and
//! planners, and the variant's overrides. It is a scenario like any other: `hazsim sweep` on it
//! gives the numbers the study reports for it. Written by toml++, so its syntax is TOML's own.

#include "hazsim/study/family.hpp"
#include "hazsim/study/scenario_generator.hpp"

#include <filesystem>
#include <string>

namespace hazsim {

//! Appends a vertex's id as the map writes it: integers stay integers.
void push_vertex_id(toml::array& ids, const Vertex& vertex);

//! "000", "001", …: the scenario's number in file names, padded to the family's count.
std::string scenario_number(std::uint32_t index, std::uint32_t count);

//! The TOML text of scenario `index` of `family`, variant `variant` (null: base). `base_text` is
//! the base scenario's text (Scenario::text: its `extends` resolved); `base` the scenario it parses
//! to (for vertex ids).
std::string generated_scenario_text(const FamilySpec& family, const std::string& base_text, const Scenario& base,
                                    const GeneratedHazards& hazards, std::uint32_t index, const VariantSpec* variant);

//! The text of the scenario file `base_file` (`base_text`: ScenarioSource::text) with the top-level keys of
//! `overrides` set and its relative map paths made absolute, so that it may be written anywhere;
//! `header` (comment lines) goes first.
std::string scenario_text_with_overrides(const std::string& base_text, const std::filesystem::path& base_file,
                                         const toml::table& overrides, const std::string& header);

} // namespace hazsim
