#include "test_util.h"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>

namespace soilbin::testing {

void ExpectClose(double actual, double expected, double abs_tol, double rel_tol,
                 const std::string& what) {
  const double tol = abs_tol + rel_tol * std::abs(expected);
  EXPECT_LE(std::abs(actual - expected), tol)
      << what << (what.empty() ? "" : ": ") << "actual " << actual << ", expected " << expected
      << " +/- " << tol;
}

std::filesystem::path TestDataPath(const std::string& relative) {
  return std::filesystem::path(SOILBIN_TEST_DATA_DIR) / relative;
}
std::filesystem::path SampleDataPath(const std::string& relative) {
  return std::filesystem::path(SOILBIN_SAMPLE_DATA_DIR) / relative;
}
std::filesystem::path SourcePath(const std::string& relative) {
  return std::filesystem::path(SOILBIN_SOURCE_DIR) / relative;
}
std::filesystem::path BinaryPath(const std::string& tool) {
  return std::filesystem::path(SOILBIN_BINARY_DIR) / "bin" / tool;
}

ScratchDir::ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "scratch";
  for (char& c : name)
    if (c == '/') c = '_';
  path_ = std::filesystem::path(SOILBIN_BINARY_DIR) / "test_scratch" /
          (name + "." + std::to_string(::getpid()));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

int RunCommand(const std::string& command, std::string* output) {
  output->clear();
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) output->append(buf.data(), n);
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace soilbin::testing
