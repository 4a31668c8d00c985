#pragma once
//! \file error.hpp
//! The two kinds of failure hazsim reports to a user. Both end the program with exit status 2
//! and one line on stderr; anything else that escapes is a bug (exit status 1).

#include <stdexcept>
#include <string>
#include <string_view>

namespace hazsim {

//! Bad input: a file that is missing, truncated, of the wrong layout or with a bad value.
//! The message names the file, the place in it and the problem, e.g.
//! "maps/a.json: links[3]: unknown target 'x'".
class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
  //! Builds "file: place: problem", leaving out an empty place.
  InputError(std::string_view file, std::string_view place, std::string_view problem);
};

//! A request that cannot be honoured as asked (an unknown word, an option out of range).
class UsageError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

//! Exit status for InputError and UsageError.
inline constexpr int kExitBadInput = 2;

} // namespace hazsim
