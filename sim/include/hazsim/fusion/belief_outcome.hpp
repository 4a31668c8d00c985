#pragma once
//! \file belief_outcome.hpp
//! One belief an observation may leave the team with, and how likely it is: the exact
//! distribution of an observation's result, for planners that reason over every outcome rather
//! than sample them (ObservationModel::outcomes, ObservationSimulator::outcomes).

#include "hazsim/core/danger.hpp"

namespace hazsim {

struct BeliefOutcome {
  DangerPmf belief{};
  double probability = 0;
};

} // namespace hazsim
