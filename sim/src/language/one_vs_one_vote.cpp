#include "hazsim/language/one_vs_one_vote.hpp"

#include <stdexcept>
#include <vector>

namespace hazsim {

int one_vs_one_vote(std::span<const int> classes, std::span<const double> decisions) {
  const std::size_t k = classes.size();
  if (k < 2 || decisions.size() != k * (k - 1) / 2) {
    throw std::invalid_argument("one-vs-one vote: need k >= 2 classes and k(k - 1)/2 decision values");
  }
  std::vector<int> votes(k, 0);
  std::size_t p = 0;
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = i + 1; j < k; ++j, ++p) {
      ++votes[decisions[p] > 0 ? i : j];
    }
  }
  std::size_t winner = 0;
  for (std::size_t c = 1; c < k; ++c) {
    if (votes[c] > votes[winner]) { // strictly more: a tie keeps the earlier class
      winner = c;
    }
  }
  return classes[winner];
}

} // namespace hazsim
