// The scheduler flags shared by the tools that run sweeps (libs/cli/scheduler_flags.h): what
// ResolveSchedulerFlags accepts, and the arguments SchedulerArguments hands on to another tool.
#include "soilbin/cli/scheduler_flags.h"

#include <gtest/gtest.h>

namespace soilbin::cli {
namespace {

namespace po = boost::program_options;

SchedulerFlagValues Parse(std::vector<std::string> args) {
  SchedulerFlagValues v;
  po::options_description desc;
  AddSchedulerFlags(&desc, &v, /*with_no_wait=*/true);
  std::vector<const char*> argv = {"tool"};
  for (const auto& a : args) argv.push_back(a.c_str());
  po::variables_map vm;
  po::store(po::parse_command_line(static_cast<int>(argv.size()), argv.data(), desc), vm);
  po::notify(vm);
  return v;
}

TEST(SchedulerFlagsTest, ArgumentsAreTheClusterFlagsGivenAndNothingElse) {
  EXPECT_TRUE(SchedulerArguments(Parse({})).empty());
  const auto v = Parse({"--scheduler", "slurm", "--slurm-partition", "short", "--slurm-time",
                        "02:00:00", "--slurm-max-concurrent", "4", "--slurm-sbatch", "--qos=long",
                        "--slurm-sbatch", "--constraint=avx2", "--no-wait", "--dry-run"});
  const std::vector<std::string> expected = {
      "--scheduler",    "slurm",      "--slurm-partition",      "short",
      "--slurm-time",   "02:00:00",   "--slurm-max-concurrent", "4",
      "--slurm-sbatch", "--qos=long", "--slurm-sbatch",         "--constraint=avx2"};
  EXPECT_EQ(SchedulerArguments(v), expected);
  // Parsed again, they give the same options.
  auto again = ResolveSchedulerFlags(Parse(SchedulerArguments(v)), {});
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ(again->slurm.partition, "short");
  EXPECT_EQ(again->slurm.max_concurrent, 4);
  EXPECT_EQ(again->slurm.extra_sbatch.size(), 2u);
  EXPECT_TRUE(again->slurm.wait);
}

TEST(SchedulerFlagsTest, CollectNeedsSlurmAndExcludesNoWaitAndDryRun) {
  auto ok = ResolveSchedulerFlags(Parse({"--scheduler", "slurm", "--slurm-collect"}), {});
  ASSERT_TRUE(ok.ok()) << ok.status().ToString();
  EXPECT_TRUE(ok->collect);
  EXPECT_FALSE(ResolveSchedulerFlags(Parse({"--slurm-collect"}), {}).ok());
  for (const char* other : {"--no-wait", "--dry-run"}) {
    auto r = ResolveSchedulerFlags(Parse({"--scheduler", "slurm", "--slurm-collect", other}), {});
    ASSERT_FALSE(r.ok()) << other;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  }
}

}  // namespace
}  // namespace soilbin::cli
