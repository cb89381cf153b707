// cli/flags.h: a subcommand's own flags parse, a flag of another subcommand is a usage error
// naming the subcommands it belongs to, a caller keeps its own --help caption and error prefix, and
// a flag bound to a std::optional is set only when given.
#include "soilbin/cli/flags.h"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

namespace soilbin::cli {
namespace {

// Two subcommands: `a` takes --speed and --depth, `b` takes --table and --speed.
struct Flags {
  std::optional<double> speed, depth;
  std::optional<std::string> table;
};

void Describe(const std::string& c, po::options_description* d, Flags* f) {
  d->add_options()("speed", OptionalValue(&f->speed), "mm/s");
  if (c == "a") d->add_options()("depth", OptionalValue(&f->depth), "mm");
  if (c == "b") d->add_options()("table", OptionalValue(&f->table), "file");
}

// Runs `tool <command> args...`; `ran` tells whether the command's work ran; `out` (when given)
// gets stdout.
int RunSub(const std::string& command, std::vector<std::string> args, Flags* f, bool* ran,
           std::string* err, const SubcommandText& text = {}, std::string* out = nullptr) {
  args.insert(args.begin(), command);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  *ran = false;
  ::testing::internal::CaptureStderr();
  if (out != nullptr) ::testing::internal::CaptureStdout();
  const int rc = ParseSubcommand(
      "tool", command, static_cast<int>(argv.size()), argv.data(), {"a", "b"},
      [f](const std::string& c, po::options_description* d, po::positional_options_description*) {
        Describe(c, d, f);
      },
      [ran] {
        *ran = true;
        return Status::Ok();
      },
      text);
  if (out != nullptr) *out = ::testing::internal::GetCapturedStdout();
  *err = ::testing::internal::GetCapturedStderr();
  return rc;
}

TEST(FlagsTest, OwnFlagsParseAndOptionalsStayUnsetWhenNotGiven) {
  Flags f;
  bool ran = false;
  std::string err;
  EXPECT_EQ(RunSub("a", {"--speed", "450", "--dep=25"}, &f, &ran, &err), 0) << err;
  EXPECT_TRUE(ran);
  EXPECT_EQ(f.speed, 450.0);
  EXPECT_EQ(f.depth, 25.0);  // An abbreviation, as the parser allows.
  EXPECT_FALSE(f.table.has_value());
}

TEST(FlagsTest, AFlagOfAnotherSubcommandIsAUsageErrorNamingIt) {
  Flags f;
  bool ran = true;
  std::string err;
  EXPECT_EQ(RunSub("a", {"--speed", "450", "--table", "t.csv"}, &f, &ran, &err), 2);
  EXPECT_FALSE(ran);
  EXPECT_FALSE(f.speed.has_value());  // Refused before anything was parsed.
  EXPECT_NE(err.find("--table is not a flag of `tool a` (it belongs to: b)"), std::string::npos)
      << err;
  EXPECT_EQ(RunSub("b", {"--depth=3"}, &f, &ran, &err), 2);
  EXPECT_NE(err.find("--depth is not a flag of `tool b` (it belongs to: a)"), std::string::npos)
      << err;
  // A flag of nobody is the parser's unknown option, still a usage error.
  EXPECT_EQ(RunSub("a", {"--nope", "1"}, &f, &ran, &err), 2);
  EXPECT_EQ(err.find("belongs to"), std::string::npos) << err;
  EXPECT_FALSE(ran);
}

// A tool may keep its own --help caption and error prefix; the foreign-flag message is the same.
TEST(FlagsTest, TheCaptionAndThePrefixAreTheCallersWhenGiven) {
  Flags f;
  bool ran = false;
  std::string err, out;
  EXPECT_EQ(RunSub("a", {"--help"}, &f, &ran, &err, {}, &out), 0);
  EXPECT_EQ(out.rfind("tool a options:\n", 0), 0u) << out;
  EXPECT_EQ(RunSub("a", {"--speed", "x"}, &f, &ran, &err), 2);
  EXPECT_EQ(err.rfind("tool a: usage error: ", 0), 0u) << err;
  const SubcommandText text{.caption = "Usage: tool a --speed MM_S", .prefix = "tool"};
  EXPECT_EQ(RunSub("a", {"--help"}, &f, &ran, &err, text, &out), 0);
  EXPECT_EQ(out.rfind("Usage: tool a --speed MM_S:\n", 0), 0u) << out;
  EXPECT_FALSE(ran);
  EXPECT_EQ(RunSub("a", {"--speed", "x"}, &f, &ran, &err, text), 2);
  EXPECT_EQ(err.rfind("tool: usage error: ", 0), 0u) << err;
  EXPECT_NE(err.find("(see tool --help)"), std::string::npos) << err;
  EXPECT_EQ(RunSub("a", {"--table", "t.csv"}, &f, &ran, &err, text), 2);
  EXPECT_NE(err.find("tool: usage error: --table is not a flag of `tool a` (it belongs to: b)"),
            std::string::npos)
      << err;
  EXPECT_FALSE(ran);
}

}  // namespace
}  // namespace soilbin::cli
