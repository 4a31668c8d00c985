#include "hazsim/distributed/mpi_launch.hpp"

#include <charconv>
#include <cstdlib>
#include <cstring>

namespace hazsim {

std::optional<int> mpi_launch_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE"}) {
    const char* text = std::getenv(name);
    int size = 0;
    if (text != nullptr && std::from_chars(text, text + std::strlen(text), size).ec == std::errc{} && size > 0) {
      return size;
    }
  }
  return std::nullopt;
}

} // namespace hazsim
