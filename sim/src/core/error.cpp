#include "hazsim/core/error.hpp"

namespace hazsim {
namespace {
std::string join_message(std::string_view file, std::string_view place, std::string_view problem) {
  std::string message(file);
  if (!place.empty()) {
    message.append(": ").append(place);
  }
  message.append(": ").append(problem);
  return message;
}
} // namespace

InputError::InputError(std::string_view file, std::string_view place, std::string_view problem)
    : std::runtime_error(join_message(file, place, problem)) {}

} // namespace hazsim
