#include "soilbin/core/file_util.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace soilbin {
namespace {

TEST(FileUtilTest, AtomicWriteCreatesDirectoriesAndReplaces) {
  testing::ScratchDir dir;
  const auto path = dir / "a/b/out.csv";
  SOILBIN_ASSERT_OK(WriteFileAtomically(path, "first\n"));
  SOILBIN_ASSERT_OK(WriteFileAtomically(path, "second\n"));
  EXPECT_EQ(*ReadFileToString(path), "second\n");
  // No temporary files are left next to the output.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(path.parent_path()))
    ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(FileUtilTest, MissingFileNamesThePath) {
  const auto r = ReadFileToString("/nonexistent/soilbin.csv");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("/nonexistent/soilbin.csv"), std::string::npos);
}

TEST(FileUtilTest, WriteIntoUnwritablePlaceFails) {
  testing::ScratchDir dir;
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "file", "x"));
  // A path below a regular file cannot be created.
  const Status s = WriteFileAtomically(dir / "file/below.csv", "y");
  EXPECT_FALSE(s.ok());
}

}  // namespace
}  // namespace soilbin
