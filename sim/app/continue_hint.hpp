#pragma once
// The hint that continues a stopped command (a sweep, a study): this very command line, run from
// the same directory, as `hazsim: to continue: …` prints it. The stopping itself is
// core/stop_on_signals.hpp.

#include "hazsim/core/stop_on_signals.hpp"

#include <initializer_list>
#include <string>
#include <string_view>

namespace hazsim::cli {

//! This very command line, run from the same directory, without the words `drop` and with
//! `append` added at the end ("" for none); in words when /proc is not there.
std::string this_command_line(std::initializer_list<std::string_view> drop, std::string_view append);

} // namespace hazsim::cli
