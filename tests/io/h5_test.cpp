#include "hazsim/core/error.hpp"
#include "hazsim/io/h5.hpp"

#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

TEST(H5, AttributesAndDatasetsRoundTrip) {
  TempDir dir;
  {
    const h5::Node file = h5::Node::create_file(dir / "f.h5");
    h5::stamp_layout(file, "hazsim-test", 3);
    file.set_attribute("pi", 3.25);
    const h5::Node group = file.create_group("g");
    group.write<std::int32_t>("m", std::vector<std::int32_t>{1, 2, 3, 4, 5, 6}, {2, 3});
    group.write_strings("s", {"a", "", "ünïcode"});
  }
  const h5::Node file = h5::Node::open_file(dir / "f.h5");
  EXPECT_NO_THROW(h5::require_layout(file, "hazsim-test", 3));
  EXPECT_DOUBLE_EQ(file.double_attribute("pi"), 3.25);
  const h5::Node group = file.group("g");
  std::vector<hsize_t> shape;
  EXPECT_EQ(group.read<double>("m", &shape), (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(shape, (std::vector<hsize_t>{2, 3}));
  EXPECT_EQ(group.read_strings("s"), (std::vector<std::string>{"a", "", "ünïcode"}));
  EXPECT_THROW(group.read_shaped<int>("m", {3, 2}), InputError);
  EXPECT_THROW(group.read_strings("m"), InputError);
  EXPECT_THROW(file.group("missing"), InputError);
}

TEST(H5, LayoutChecksNameTheFile) {
  TempDir dir;
  { h5::stamp_layout(h5::Node::create_file(dir / "f.h5"), "hazsim-other", 1); }
  const h5::Node file = h5::Node::open_file(dir / "f.h5");
  try {
    h5::require_layout(file, "hazsim-test", 1);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("f.h5: is a 'hazsim-other' file, expected 'hazsim-test'"));
  }
}

TEST(H5, ForeignAndMissingFilesAreInputErrors) {
  TempDir dir;
  testing::write_text(dir / "text.h5", "not hdf5 at all");
  EXPECT_THROW(h5::Node::open_file(dir / "text.h5"), InputError);
  EXPECT_THROW(h5::Node::open_file(dir / "missing.h5"), InputError);
  testing::write_text(dir / "empty.h5", "");
  EXPECT_THROW(h5::Node::open_file(dir / "empty.h5"), InputError);
}

} // namespace
} // namespace hazsim
