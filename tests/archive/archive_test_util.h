// Helpers for the archive tests: a scratch copy of the example processed session.
#ifndef SOILBIN_TESTS_ARCHIVE_ARCHIVE_TEST_UTIL_H_
#define SOILBIN_TESTS_ARCHIVE_ARCHIVE_TEST_UTIL_H_

#include <filesystem>
#include <string>

#include "soilbin/core/file_util.h"
#include "test_util.h"

namespace soilbin::archive {

// Copies sample_data/archive_example/ to `dir`/`name` and returns the copy's path.
inline std::filesystem::path CopyExample(const testing::ScratchDir& dir,
                                         const std::string& name = "processed") {
  const std::filesystem::path to = dir / name;
  std::filesystem::copy(testing::SampleDataPath("archive_example"), to,
                        std::filesystem::copy_options::recursive);
  return to;
}

// Replaces the first occurrence of `from` by `to` in the file (the test's own scratch copy).
inline void Edit(const std::filesystem::path& file, const std::string& from,
                 const std::string& to) {
  auto text = ReadFileToString(file);
  ASSERT_TRUE(text.ok()) << text.status().ToString();
  const std::size_t pos = text->find(from);
  ASSERT_NE(pos, std::string::npos) << from << " not in " << file;
  text->replace(pos, from.size(), to);
  SOILBIN_ASSERT_OK(WriteFileAtomically(file, *text));
}

}  // namespace soilbin::archive

#endif  // SOILBIN_TESTS_ARCHIVE_ARCHIVE_TEST_UTIL_H_
