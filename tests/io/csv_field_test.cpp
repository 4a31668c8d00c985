// RFC 4180 quoting of a CSV text field.

#include "hazsim/io/csv_field.hpp"

#include <gtest/gtest.h>

namespace hazsim {
namespace {

TEST(CsvField, LeavesPlainTextAsItIs) {
  EXPECT_EQ(csv_field("risk-aware"), "risk-aware");
  EXPECT_EQ(csv_field("VL-10"), "VL-10");
  EXPECT_EQ(csv_field(""), "");
  EXPECT_EQ(csv_field(" spaced out "), " spaced out "); // spaces are part of a field (RFC 4180 §2.4)
}

TEST(CsvField, QuotesCommasQuotesAndLineBreaks) {
  EXPECT_EQ(csv_field("risk-aware, tuned"), "\"risk-aware, tuned\"");
  EXPECT_EQ(csv_field("the \"gym\" door"), "\"the \"\"gym\"\" door\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field("carriage\rreturn"), "\"carriage\rreturn\"");
  EXPECT_EQ(csv_field("\""), "\"\"\"\"");
}

} // namespace
} // namespace hazsim
