// A table declared once (io/table.hpp) and its renderings: CSV with every number exact and text
// quoted as RFC 4180 says, aligned text and Markdown for people (headings, shown values, machine
// columns left out, widths counted in characters), and an HDF5 group with a NULL mask.

#include "hazsim/io/h5.hpp"
#include "hazsim/io/table.hpp"
#include "hazsim/io/table_csv.hpp"
#include "hazsim/io/table_h5.hpp"
#include "hazsim/io/table_text.hpp"

#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <sstream>

namespace hazsim {
namespace {

using ::testing::HasSubstr;

struct Row {
  std::string name;
  std::int64_t count;
  double rate;
  std::optional<double> gain;
};

const std::vector<Row> kRows{{"risk-aware", 3, 0.1, 0.019}, {"τ, \"quoted\"", 120, 1.0 / 3.0, std::nullopt}};

ExportTable example() {
  const auto& rows = kRows;
  ExportTable table{"example", rows.size(), {}, {"name"}};
  table.columns = {
      text_column("name", [&rows](std::size_t r) { return rows[r].name; }),
      integer_column("count", [&rows](std::size_t r) { return rows[r].count; }).titled("n"),
      real_column("rate", [&rows](std::size_t r) { return rows[r].rate; }).titled("success %").shown(percent(1)),
      optional_real_column("gain", [&rows](std::size_t r) { return rows[r].gain; }).shown(signed_points(1)),
      text_column("source", [](std::size_t) { return std::string("surrogate"); }).for_machines_only(),
  };
  return table;
}

TEST(Table, CsvHoldsEveryColumnAndEveryNumberExactly) {
  const std::string csv = table_csv(example());
  std::istringstream lines(csv);
  std::string header, first, second;
  std::getline(lines, header);
  std::getline(lines, first);
  std::getline(lines, second);
  EXPECT_EQ(header, "name,count,rate,gain,source");
  EXPECT_EQ(first, "risk-aware,3,0.1,0.019,surrogate");
  EXPECT_THAT(second, ::testing::StartsWith("\"τ, \"\"quoted\"\"\",120,"));
  EXPECT_THAT(second, ::testing::EndsWith(",,surrogate")); // NULL: an empty field
  // The third of a run reads back as the very same double.
  const std::string rate = second.substr(second.find(",120,") + 5, second.find(",,") - second.find(",120,") - 5);
  EXPECT_EQ(std::strtod(rate.c_str(), nullptr), 1.0 / 3.0);
}

TEST(Table, TextAlignsHeadingsAndShownValuesAndLeavesMachineColumnsOut) {
  const std::string text = table_text(example(), "  ");
  EXPECT_EQ(text, "  name           n  success %  gain\n"
                  "  risk-aware     3       10.0  +1.9\n"
                  "  τ, \"quoted\"  120       33.3     —\n");
  EXPECT_THAT(text, ::testing::Not(HasSubstr("surrogate")));
}

TEST(Table, MarkdownRightAlignsNumbersAndEscapesBars) {
  ExportTable table = example();
  table.columns[0] = text_column("name", [](std::size_t r) { return r == 0 ? std::string("a|b") : std::string("c"); });
  const std::string markdown = table_markdown(table);
  EXPECT_THAT(markdown, ::testing::StartsWith("| name | n | success % | gain |\n| --- | ---: | ---: | ---: |\n"));
  EXPECT_THAT(markdown, HasSubstr("| a\\|b | 3 | 10.0 | +1.9 |\n"));
  EXPECT_THAT(markdown, HasSubstr("| c | 120 | 33.3 | — |\n"));
}

TEST(Table, Hdf5HoldsADatasetPerColumnAndMasksTheNulls) {
  testing::TempDir dir;
  {
    const h5::Node file = h5::Node::create_file(dir / "t.h5");
    write_table_h5(file, example());
  }
  const h5::Node group = h5::Node::open_file(dir / "t.h5").group("example");
  EXPECT_EQ(group.string_attribute("columns"), "name,count,rate,gain,source");
  EXPECT_EQ(group.string_attribute("key"), "name");
  EXPECT_EQ(group.read_strings("name"), (std::vector<std::string>{"risk-aware", "τ, \"quoted\""}));
  EXPECT_EQ(group.read<std::int64_t>("count"), (std::vector<std::int64_t>{3, 120}));
  EXPECT_EQ(group.read<double>("rate"), (std::vector<double>{0.1, 1.0 / 3.0}));
  EXPECT_EQ(group.read<double>("gain"), (std::vector<double>{0.019, 0.0}));
  EXPECT_EQ(group.read<std::uint8_t>("gain_present"), (std::vector<std::uint8_t>{1, 0}));
  EXPECT_FALSE(group.has("rate_present"));
}

} // namespace
} // namespace hazsim
