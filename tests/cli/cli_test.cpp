#include "soilbin/cli/cli.h"

#include <gtest/gtest.h>

#include "soilbin/cli/exit_code.h"
#include "soilbin/core/logging.h"

namespace soilbin::cli {
namespace {

// Runs ParseAndRun on `args` with one required flag --x.
int RunTool(std::vector<std::string> args, int* x_out, const Status& result = Status::Ok()) {
  std::vector<char*> argv;
  args.insert(args.begin(), "tool");
  for (auto& a : args) argv.push_back(a.data());
  po::options_description desc("t");
  int x = 0;
  desc.add_options()("x", po::value(&x)->required(), "x");
  const int rc =
      ParseAndRun("tool", static_cast<int>(argv.size()), argv.data(), desc, nullptr, [&] {
        *x_out = x;
        return result;
      });
  return rc;
}

TEST(CliTest, ExitCodes) {
  int x = 0;
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunTool({"--x", "3"}, &x), kExitOk);
  EXPECT_EQ(x, 3);
  EXPECT_EQ(RunTool({"--help"}, &x), kExitOk);                 // --help wins over a missing flag.
  EXPECT_EQ(RunTool({}, &x), kExitUsage);                      // Missing required flag.
  EXPECT_EQ(RunTool({"--x", "three"}, &x), kExitUsage);        // Bad value.
  EXPECT_EQ(RunTool({"--x", "1", "--nope"}, &x), kExitUsage);  // Unknown flag.
  EXPECT_EQ(RunTool({"--x", "1", "-q", "-v"}, &x), kExitUsage);
  EXPECT_EQ(RunTool({"--x", "1"}, &x, DataError("bad")), kExitFailure);
  EXPECT_EQ(RunTool({"--x", "1"}, &x, InvalidArgumentError("bad option")), kExitUsage);
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(out.find("--verbose"), std::string::npos);
  EXPECT_NE(err.find("tool: usage error"), std::string::npos);
  EXPECT_NE(err.find("tool: error: data error: bad"), std::string::npos);
  SetVerbosity(Verbosity::kNormal);
}

TEST(CliTest, QuietSetsVerbosity) {
  int x = 0;
  EXPECT_EQ(RunTool({"--x", "1", "-q"}, &x), kExitOk);
  EXPECT_EQ(GetVerbosity(), Verbosity::kQuiet);
  SetVerbosity(Verbosity::kNormal);
}

TEST(CliTest, Subcommands) {
  const std::vector<Subcommand> subs = {{"a", "first", [](int argc, char**) { return argc; }},
                                        {"b", "second", [](int, char**) { return 7; }}};
  auto run = [&](std::vector<std::string> args) {
    args.insert(args.begin(), "tool");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    return RunSubcommands("tool", static_cast<int>(argv.size()), argv.data(), subs);
  };
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run({"a", "--x", "1"}), 3);  // argv from the subcommand name on.
  EXPECT_EQ(run({"b"}), 7);
  EXPECT_EQ(run({}), kExitUsage);
  EXPECT_EQ(run({"c"}), kExitUsage);
  EXPECT_EQ(run({"--help"}), kExitOk);
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(out.find("Usage: tool a|b"), std::string::npos) << out;
  EXPECT_NE(err.find("unknown command 'c'"), std::string::npos);
}

}  // namespace
}  // namespace soilbin::cli
