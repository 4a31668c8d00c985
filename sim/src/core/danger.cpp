#include "hazsim/core/danger.hpp"

#include <algorithm>
#include <numeric>

namespace hazsim {

DangerPmf pmf_from_votes(const DangerVotes& votes) {
  const int total = std::accumulate(votes.begin(), votes.end(), 0);
  DangerPmf pmf{};
  for (int level = 0; level < kDangerLevels; ++level) {
    pmf[level] = total > 0 ? static_cast<double>(votes[level]) / total : 0.0;
  }
  return pmf;
}

bool has_tied_mode(const DangerVotes& votes) {
  const int top = *std::max_element(votes.begin(), votes.end());
  return std::count(votes.begin(), votes.end(), top) > 1;
}

int ground_truth_level(const DangerVotes& votes) {
  const int top = *std::max_element(votes.begin(), votes.end());
  int level_sum = 0;
  int tied = 0;
  for (int level = 0; level < kDangerLevels; ++level) {
    if (votes[level] == top) {
      level_sum += level + 1;
      ++tied;
    }
  }
  return level_sum / tied; // integer division of positive numbers is the floor
}

} // namespace hazsim
