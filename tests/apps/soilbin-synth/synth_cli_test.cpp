// soilbin-synth end to end: its subcommands in --help, a log written where --out says, and a
// flag of the other subcommand refused by name before anything is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "test_util.h"

namespace soilbin {
namespace {

using testing::BinaryPath;
using testing::RunCommand;
using testing::ScratchDir;

std::string Synth() { return BinaryPath("soilbin-synth").string(); }

TEST(SynthCliTest, HelpAndALog) {
  ScratchDir dir;
  std::string out;
  EXPECT_EQ(RunCommand(Synth() + " --help", &out), 0) << out;
  EXPECT_NE(out.find("log"), std::string::npos) << out;
  EXPECT_NE(out.find("session"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(Synth() + " log --help", &out), 0) << out;
  EXPECT_NE(out.find("Usage: soilbin-synth log --out DIR [options]"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(Synth() + " log --out " + (dir / "log").string(), &out), 0) << out;
  EXPECT_TRUE(std::filesystem::exists(dir / "log" / "truth.json"));
}

// Each subcommand has its own flags: one of the other subcommand's is a usage error (exit 2),
// named in the message, and nothing is written.
TEST(SynthCliTest, AFlagOfTheOtherSubcommandIsAUsageError) {
  ScratchDir dir;
  const std::string o = (dir / "o").string();
  std::string out;
  EXPECT_EQ(RunCommand(Synth() + " log --out " + o + " --conditions c.csv", &out), 2) << out;
  EXPECT_NE(out.find("--conditions is not a flag of `soilbin-synth log` (it belongs to: session)"),
            std::string::npos)
      << out;
  EXPECT_EQ(RunCommand(Synth() + " session --out " + o + " --speed-mm-s 300", &out), 2) << out;
  EXPECT_NE(out.find("--speed-mm-s is not a flag of `soilbin-synth session` (it belongs to: log)"),
            std::string::npos)
      << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "o"));
}

}  // namespace
}  // namespace soilbin
