// SPDX-License-Identifier: BSD-3-Clause
#include "support/test_support.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"

namespace wsm::io {
namespace {

TEST(FileAccess, AtomicWriteReplacesAndLeavesNoTemporary) {
  test::ScratchDir dir;
  write_file_atomic(dir / "f.txt", "first");
  write_file_atomic(dir / "f.txt", "second, longer");
  EXPECT_EQ(read_file(dir / "f.txt"), "second, longer");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

TEST(FileAccess, FailedWriteKeepsTheOldFile) {
  test::ScratchDir dir;
  write_file_atomic(dir / "f.txt", "old");
  // Writing into a folder that does not exist fails before anything is touched.
  EXPECT_THROW_WITH(write_file_atomic(dir / "missing" / "f.txt", "new"), FileError, "cannot create a temporary");
  // The target is a folder: rename fails, the temporary is removed.
  std::filesystem::create_directories(dir / "d");
  EXPECT_THROW_WITH(write_file_atomic(dir / "d", "x"), FileError, "cannot replace");
  EXPECT_EQ(read_file(dir / "f.txt"), "old");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 2);
}

TEST(FileAccess, ReadErrors) {
  test::ScratchDir dir;
  EXPECT_THROW_WITH(read_file(dir / "none"), FileError, "cannot open");
  EXPECT_THROW_WITH(read_file(dir.path()), FileError, "is a folder");
  write_file_atomic(dir / "big", std::string(100, 'x'));
  EXPECT_THROW_WITH(read_file(dir / "big", 10), FileError, "more than the limit of 10");
  write_file_atomic(dir / "empty", "");
  EXPECT_EQ(read_file(dir / "empty"), "");
}

}  // namespace
}  // namespace wsm::io
