#pragma once
//! \file fusion_settings_io.hpp
//! The Bayes model's settings inside a file that was computed with them (the fusion table, the
//! tempering fit, the reliability of ŝ): the attribute `likelihood_floor` and the dataset `prior`
//! (five probabilities), written and read — and checked — in one place.

#include "hazsim/fusion/fusion.hpp"
#include "hazsim/io/h5.hpp"

namespace hazsim {

void write_fusion_settings(const h5::Node& node, const FusionSettings& settings);

//! InputError naming the file and the object for a floor outside (0, 1) or a prior that is not a PMF
//! of five positive numbers.
FusionSettings read_fusion_settings(const h5::Node& node);

} // namespace hazsim
