#pragma once
//! \file tempering_report.hpp
//! The fitted exponents of tempered fusion (fusion/tempering.hpp) as a table (io/table.hpp): per
//! number of words k its α_k, the fit images, the mean log-loss at α_k and at α = 1 (plain
//! fusion), the gain, and whether α_k lies at an end of the search interval.

#include "hazsim/fusion/tempering.hpp"
#include "hazsim/io/table.hpp"

namespace hazsim {

ExportTable tempering_table(const FusionTempering& tempering);

} // namespace hazsim
