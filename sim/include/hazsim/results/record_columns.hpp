#pragma once
//! \file record_columns.hpp
//! Mission records split into one column per field, in record order (run, then cell): the shape
//! in which results.h5 and the sweep journal's block files store them.

#include "hazsim/engine/mission.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace hazsim {

struct RecordColumns {
  std::vector<std::uint8_t> success; //!< 1 when the mission reached an exit
  std::vector<std::uint8_t> end;     //!< MissionEnd as its number
  std::vector<std::uint32_t> steps;
  std::vector<std::uint32_t> replans;
  std::vector<std::uint32_t> final_vertex;
  std::vector<double> time;
  std::vector<double> path_length;

  //! The columns of `records`, element i from records[i].
  static RecordColumns of(std::span<const MissionRecord> records);
};

} // namespace hazsim
