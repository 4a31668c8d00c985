#include "hazsim/core/error.hpp"
#include "hazsim/io/h5.hpp"

#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <vector>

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

// A damaged file whose text attribute holds an array of strings (found by the long fuzz campaign:
// reading it as one string wrote the array past the buffer): a one-line InputError.
TEST(H5, AStringAttributeHoldingSeveralStringsIsRefused) {
  TempDir dir;
  {
    const h5::Node file = h5::Node::create_file(dir / "array.h5");
    const hsize_t count = 8;
    const hid_t space = H5Screate_simple(1, &count, nullptr);
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    const hid_t attribute = H5Acreate2(file.id(), "filetype", type, space, H5P_DEFAULT, H5P_DEFAULT);
    std::vector<const char*> values(count, "text");
    H5Awrite(attribute, type, values.data());
    H5Aclose(attribute);
    H5Tclose(type);
    H5Sclose(space);
  }
  const h5::Node file = h5::Node::open_file(dir / "array.h5");
  const std::string message = testing::input_error_message([&] { (void)file.string_attribute("filetype"); });
  EXPECT_THAT(message, ::testing::HasSubstr("attribute 'filetype' is not one string"));
}

} // namespace
} // namespace hazsim
