#pragma once
//! \file observation_detail.hpp
//! The estimates one observation of a vertex fused, kept for traces: the CNN's level y_V and the
//! words heard, each with the level y_L the language model gave it. ObservationModel::observe
//! fills it only when asked (a traced mission); the sweep never does.

#include <cstdint>
#include <utility>
#include <vector>

namespace hazsim {

//! The estimates one observation fused (for traces).
struct ObservationDetail {
  int vision = 0;                                        //!< y_V fused, 0 if none
  std::vector<std::pair<std::uint32_t, int>> words;      //!< (dataset keyword index, y_L)
  bool operator==(const ObservationDetail&) const = default;
};

} // namespace hazsim
