#include "soilbin/cli/command_set.h"

#include <gtest/gtest.h>

#include "soilbin/cli/optional_value.h"
#include "soilbin/core/cli.h"
#include "soilbin/core/logging.h"

namespace soilbin::cli {
namespace {

namespace po = boost::program_options;

// A tool with two commands: `put NAME [--force]` and `list [--limit N]`, and a common --db.
struct Tool {
  std::string db, ran, operand;
  bool force = false;
  int limit = 0;
  std::string err;  // stderr of the last Run.

  int Run(std::vector<std::string> args) {
    args.insert(args.begin(), "tool");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    po::options_description common("common");
    common.add_options()("db", po::value(&db)->default_value("x.db"), "database");
    po::options_description put("put");
    put.add_options()("force", po::bool_switch(&force), "overwrite");
    po::options_description list("list");
    list.add_options()("limit", po::value(&limit)->default_value(10), "rows");
    CommandSet set;
    set.tool = "tool";
    set.usage = "Usage: tool COMMAND\n";
    set.common = &common;
    set.groups = {&put, &list};
    const auto record = [this](const char* name) {
      return [this, name](const std::string& arg) {
        ran = name;
        operand = arg;
        return arg == "bad" ? InvalidArgumentError("bad name") : Status::Ok();
      };
    };
    set.commands = {{"put", "NAME", {"force"}, record("put")},
                    {"list", "", {"limit"}, record("list")}};
    ran.clear();
    ::testing::internal::CaptureStderr();
    ::testing::internal::CaptureStdout();
    const int rc = RunCommandSet(set, static_cast<int>(argv.size()), argv.data());
    err = ::testing::internal::GetCapturedStderr();
    ::testing::internal::GetCapturedStdout();
    SetVerbosity(Verbosity::kNormal);
    return rc;
  }
};

TEST(CommandSetTest, RunsTheCommandWithItsOperandAndFlags) {
  Tool t;
  EXPECT_EQ(t.Run({"put", "a", "--force", "--db", "y.db"}), kExitOk) << t.err;
  EXPECT_EQ(t.ran, "put");
  EXPECT_EQ(t.operand, "a");
  EXPECT_TRUE(t.force);
  EXPECT_EQ(t.db, "y.db");
  EXPECT_EQ(t.Run({"--limit", "3", "list", "-q"}), kExitOk) << t.err;  // Flags before COMMAND.
  EXPECT_EQ(t.ran, "list");
  EXPECT_EQ(t.limit, 3);
  EXPECT_EQ(t.Run({"put", "bad"}), kExitUsage);  // An InvalidArgument from the command.
  EXPECT_NE(t.err.find("tool: error: invalid argument: bad name"), std::string::npos) << t.err;
}

TEST(CommandSetTest, AFlagOfAnotherCommandIsAUsageErrorNamingIt) {
  Tool t;
  EXPECT_EQ(t.Run({"list", "--force"}), kExitUsage);
  EXPECT_NE(t.err.find("tool: usage error: --force does not apply to 'list'"), std::string::npos)
      << t.err;
  EXPECT_EQ(t.Run({"put", "a", "--limit", "2"}), kExitUsage);
  EXPECT_NE(t.err.find("--limit does not apply to 'put'"), std::string::npos) << t.err;
  EXPECT_TRUE(t.ran.empty());  // Nothing ran.
  // A flag's default is not "given": list takes --db (common) and its own --limit default.
  EXPECT_EQ(t.Run({"put", "a"}), kExitOk) << t.err;
}

TEST(CommandSetTest, CommandAndOperandErrors) {
  Tool t;
  EXPECT_EQ(t.Run({}), kExitUsage);
  EXPECT_NE(t.err.find("missing COMMAND (put, list)"), std::string::npos) << t.err;
  EXPECT_EQ(t.Run({"get"}), kExitUsage);
  EXPECT_NE(t.err.find("unknown command 'get', expected put or list"), std::string::npos) << t.err;
  EXPECT_EQ(t.Run({"put"}), kExitUsage);
  EXPECT_NE(t.err.find("'put' needs a NAME"), std::string::npos) << t.err;
  EXPECT_EQ(t.Run({"list", "extra"}), kExitUsage);
  EXPECT_NE(t.err.find("'list' takes no argument, found 'extra'"), std::string::npos) << t.err;
  EXPECT_EQ(t.Run({"list", "--nope"}), kExitUsage);
  EXPECT_EQ(t.Run({"list", "-q", "-v"}), kExitUsage);
  EXPECT_TRUE(t.ran.empty());
  EXPECT_EQ(t.Run({"--help"}), kExitOk);  // --help needs no COMMAND.
}

TEST(OptionalValueTest, SetOnlyWhenGivenAndParsedValuesAreUsageErrors) {
  std::optional<double> rate;
  std::optional<int> mode;
  const auto parse_mode = [](const std::string& s) -> Result<int> {
    if (s == "one") return 1;
    return InvalidArgumentError("--mode '" + s + "': expected one");
  };
  const auto parse = [&](std::vector<std::string> args) {
    po::options_description desc;
    desc.add_options()("rate", OptionalValue(&rate), "")("mode", ParsedValue(&mode, parse_mode),
                                                         "");
    args.insert(args.begin(), "tool");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    po::variables_map vm;
    po::store(po::parse_command_line(static_cast<int>(argv.size()), argv.data(), desc), vm);
    po::notify(vm);
  };
  parse({});
  EXPECT_FALSE(rate.has_value());
  EXPECT_FALSE(mode.has_value());
  parse({"--rate", "0", "--mode", "one"});
  EXPECT_EQ(rate, 0.0);  // Zero is a value, not "unset".
  EXPECT_EQ(mode, 1);
  try {
    parse({"--mode", "two"});
    FAIL() << "no error";
  } catch (const po::error& e) {
    EXPECT_STREQ(e.what(), "--mode 'two': expected one");
  }
}

}  // namespace
}  // namespace soilbin::cli
