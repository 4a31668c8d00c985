#pragma once
//! \file pmf_table_io.hpp
//! Per-item danger estimates as two HDF5 datasets: `prediction` int8 [n] (1..5, 0 = none) and a
//! float64 [n, 5] table of PMFs (probabilities or confidences; all zero where there is none).
//! Reading checks the invariants: levels in 0..5, and each row of an item with an estimate a PMF
//! (finite, non-negative, summing to 1 within 1e-9).

#include "hazsim/core/danger.hpp"
#include "hazsim/io/h5.hpp"

#include <cstdint>
#include <string_view>
#include <vector>

namespace hazsim {

void write_estimates(const h5::Node& group, std::string_view pmf_name, const std::vector<std::int8_t>& prediction,
                     const std::vector<DangerPmf>& pmfs);

//! Reads both datasets, which must hold `count` rows.
void read_estimates(const h5::Node& group, std::string_view pmf_name, std::size_t count,
                    std::vector<std::int8_t>& prediction, std::vector<DangerPmf>& pmfs);

} // namespace hazsim
