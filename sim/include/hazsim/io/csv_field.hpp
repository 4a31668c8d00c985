#pragma once
//! \file csv_field.hpp
//! A text field of a CSV line as RFC 4180 (section 2) writes it: a field holding a comma, a double
//! quote, a carriage return or a line feed is enclosed in double quotes, with each double quote
//! inside doubled; any other field is written as it is, so that plain names stay plain.

#include <string>
#include <string_view>

namespace hazsim {

std::string csv_field(std::string_view text);

} // namespace hazsim
