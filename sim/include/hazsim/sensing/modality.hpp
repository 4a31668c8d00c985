#pragma once
//! \file modality.hpp
//! What the team can sense (docs/semantics.md §3.3), named as in the paper's Fig. 8:
//!   no-sensor        nothing: every belief stays uniform
//!   vision           the robot's CNN estimate y_V of each observed vertex
//!   L-k              k keywords the human says about it (k = 1, 2, …), each classified to y_L
//!   VL-k             both, fused with Bayes' rule
//!   VLt-k            both, with the words' likelihood tempered by the fitted α_k (fusion/tempering.hpp):
//!                    beyond the paper, for the k words' shared evidence
//!   full-knowledge   the paper's: the whole map known from the start as δ(mode_j)
//!   oracle           the whole map known from the start as the true PMFs p_j (our upper bound)

#include <optional>
#include <string>
#include <string_view>

namespace hazsim {

enum class ModalityKind { no_sensor, vision, language, vision_language, vision_language_tempered, full_knowledge, oracle };

struct Modality {
  ModalityKind kind = ModalityKind::no_sensor;
  int words = 0; //!< k for L-k, VL-k and VLt-k; 0 otherwise

  bool uses_vision() const {
    return kind == ModalityKind::vision || kind == ModalityKind::vision_language || tempered();
  }
  bool uses_language() const {
    return kind == ModalityKind::language || kind == ModalityKind::vision_language || tempered();
  }
  //! VLt-k: the words' likelihood is raised to α_k.
  bool tempered() const { return kind == ModalityKind::vision_language_tempered; }
  //! Full knowledge and the oracle know every vertex from the start; nothing is observed.
  bool knows_map() const { return kind == ModalityKind::full_knowledge || kind == ModalityKind::oracle; }
  //! "no-sensor", "vision", "L-3", "VL-10", "full-knowledge", "oracle".
  std::string name() const;
  bool operator==(const Modality&) const = default;
};

//! The modality names a scenario may use, for messages.
inline constexpr std::string_view kModalityNames =
    "no-sensor, vision, L-k, VL-k, VLt-k with k ≥ 1, full-knowledge, oracle";

//! Parses a modality name; nullopt for anything else (k must be a positive integer without sign
//! or leading zeros: "L-0", "VL-01" and "L-x" are refused).
std::optional<Modality> parse_modality(std::string_view name);

//! "unknown modality 'NAME' (known: …)", ending "; did you mean 'VL-10'?" when NAME looks like a
//! typo of a modality name (the names that take k are tried with the digits NAME holds).
std::string unknown_modality_message(std::string_view name);

} // namespace hazsim
