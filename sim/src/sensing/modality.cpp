#include "hazsim/sensing/modality.hpp"

#include "hazsim/core/nearest_name.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <vector>

namespace hazsim {

std::string Modality::name() const {
  switch (kind) {
  case ModalityKind::no_sensor: return "no-sensor";
  case ModalityKind::vision: return "vision";
  case ModalityKind::language: return "L-" + std::to_string(words);
  case ModalityKind::vision_language: return "VL-" + std::to_string(words);
  case ModalityKind::vision_language_tempered: return "VLt-" + std::to_string(words);
  case ModalityKind::full_knowledge: return "full-knowledge";
  case ModalityKind::oracle: return "oracle";
  }
  return "?";
}

namespace {
std::optional<int> word_count(std::string_view digits) {
  if (digits.empty() || digits.front() == '0' || digits.size() > 6) {
    return std::nullopt;
  }
  int value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error != std::errc() || end != digits.data() + digits.size()) {
    return std::nullopt;
  }
  return value;
}
} // namespace

std::optional<Modality> parse_modality(std::string_view name) {
  if (name == "no-sensor") {
    return Modality{ModalityKind::no_sensor, 0};
  }
  if (name == "vision") {
    return Modality{ModalityKind::vision, 0};
  }
  if (name == "full-knowledge") {
    return Modality{ModalityKind::full_knowledge, 0};
  }
  if (name == "oracle") {
    return Modality{ModalityKind::oracle, 0};
  }
  for (const auto& [prefix, kind] : {std::pair{std::string_view("VLt-"), ModalityKind::vision_language_tempered},
                                     std::pair{std::string_view("VL-"), ModalityKind::vision_language},
                                     std::pair{std::string_view("L-"), ModalityKind::language}}) {
    if (name.starts_with(prefix)) {
      if (const auto k = word_count(name.substr(prefix.size()))) {
        return Modality{kind, *k};
      }
      return std::nullopt;
    }
  }
  return std::nullopt;
}

std::string unknown_modality_message(std::string_view name) {
  std::vector<std::string> candidates{"no-sensor", "vision", "full-knowledge", "oracle"};
  // "VL10" means VL-10: the counted names are offered with the first run of digits written.
  const auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  const auto first = std::find_if(name.begin(), name.end(), digit);
  const std::string_view digits(first, std::find_if_not(first, name.end(), digit));
  if (word_count(digits)) {
    for (const char* prefix : {"L-", "VL-", "VLt-"}) {
      candidates.push_back(prefix + std::string(digits));
    }
  }
  return "unknown modality '" + std::string(name) + "' (known: " + std::string(kModalityNames) + ")" +
         did_you_mean(name, candidates);
}

} // namespace hazsim
