#include "hazsim/core/danger_draw.hpp"

#include <cstddef>

namespace hazsim {

int level_at(const DangerPmf& pmf, double u) {
  double below = 0;
  int level = 1;
  while (level < kDangerLevels && u >= below + pmf[static_cast<std::size_t>(level - 1)]) {
    below += pmf[static_cast<std::size_t>(level - 1)];
    ++level;
  }
  return level;
}

} // namespace hazsim
