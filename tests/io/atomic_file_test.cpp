#include "hazsim/io/atomic_file.hpp"
#include "hazsim/io/text_file.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

namespace hazsim {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

TEST(AtomicFile, NothingAppearsWithoutCommit) {
  TempDir dir;
  {
    AtomicFile file(dir / "sub" / "out.txt");
    testing::write_text(file.temporary_path(), "half");
    EXPECT_FALSE(fs::exists(dir / "sub" / "out.txt"));
  }
  EXPECT_FALSE(fs::exists(dir / "sub" / "out.txt"));
  EXPECT_TRUE(fs::is_empty(dir / "sub")); // the temporary is gone too
}

TEST(AtomicFile, CommitReplacesTheDestination) {
  TempDir dir;
  testing::write_text(dir / "out.txt", "old");
  write_file_atomically(dir / "out.txt", "new");
  EXPECT_EQ(read_file(dir / "out.txt"), "new");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

} // namespace
} // namespace hazsim
