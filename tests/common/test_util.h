// Helpers shared by every soilbin test.
#ifndef SOILBIN_TESTS_COMMON_TEST_UTIL_H_
#define SOILBIN_TESTS_COMMON_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "soilbin/core/status.h"

namespace soilbin::testing {

// EXPECT that |actual - expected| <= abs_tol + rel_tol * |expected|, with a readable message.
void ExpectClose(double actual, double expected, double abs_tol, double rel_tol = 0.0,
                 const std::string& what = "");

std::filesystem::path TestDataPath(const std::string& relative);    // tests/data/<relative>
std::filesystem::path SampleDataPath(const std::string& relative);  // sample_data/<relative>
std::filesystem::path SourcePath(const std::string& relative);      // repository root
std::filesystem::path BinaryPath(const std::string& tool);          // <build>/bin/<tool>

// A fresh directory under the build tree, unique to the running test, removed at exit.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// Runs a shell command, capturing stdout+stderr into `output`; returns the exit status.
int RunCommand(const std::string& command, std::string* output);

}  // namespace soilbin::testing

#define SOILBIN_ASSERT_OK(expr)                            \
  do {                                                     \
    const ::soilbin::Status soilbin_s_ = (expr);           \
    ASSERT_TRUE(soilbin_s_.ok()) << soilbin_s_.ToString(); \
  } while (false)
#define SOILBIN_EXPECT_OK(expr)                            \
  do {                                                     \
    const ::soilbin::Status soilbin_s_ = (expr);           \
    EXPECT_TRUE(soilbin_s_.ok()) << soilbin_s_.ToString(); \
  } while (false)

#endif  // SOILBIN_TESTS_COMMON_TEST_UTIL_H_
