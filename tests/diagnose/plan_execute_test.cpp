// plan --execute's runner (diagnose/plan.h ExecutePlan), local and in its Slurm mode, with a
// stand-in for `soilbin-dem sweep` (a shell script that plays the sweep's --no-wait,
// --slurm-collect and --dry-run contract, docs/scale-out.md) so that the order of the phases, the
// resumption and the failure rules are checked without a cluster; the real daemons are in
// tests/sweep/slurm_cluster_test.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "soilbin/core/logging.h"
#include "soilbin/diagnose/plan.h"
#include "test_util.h"

namespace soilbin::diagnose {
namespace {

namespace fs = std::filesystem;

// The stand-in: `sweep.sh TABLE [scheduler args]`.
//  local: writes TABLE;
//  --no-wait: TABLE.queued present: refuses (exit 1, an earlier job is still queued); TABLE.done
//    present (every unit has a result): writes TABLE; else records a submission in TABLE.sub;
//  --slurm-collect: TABLE.cancelled present: exit 1, no table; else writes TABLE;
//  --dry-run: prints a batch script line.
constexpr char kStandIn[] = R"(#!/bin/sh
t=$1; shift
case " $* " in
  *" --dry-run "*) echo "#SBATCH --array=0-0 $t"; exit 0;;
  *" --no-wait "*) [ -f "$t.queued" ] && exit 1
                   [ -f "$t.done" ] && { echo ok > "$t"; exit 0; }
                   echo "$*" >> "$t.sub"; exit 0;;
  *" --slurm-collect "*) [ -f "$t.cancelled" ] && exit 1; echo ok > "$t"; exit 0;;
  *) echo ok > "$t";;
esac
)";

struct Fixture {
  soilbin::testing::ScratchDir dir;
  std::vector<PlannedRun> runs;
  Fixture() {
    std::ofstream(dir / "sweep.sh") << kStandIn;
    for (const char* name : {"baseline", "fp_a"}) {
      PlannedRun r;
      r.name = name;
      r.table = (dir / (std::string(name) + ".csv")).string();
      r.command = "sh " + (dir / "sweep.sh").string() + " " + r.table;
      runs.push_back(r);
    }
    SetVerbosity(Verbosity::kQuiet);
  }
  int Submissions(const PlannedRun& r) const {
    std::ifstream in(r.table + ".sub");
    int n = 0;
    for (std::string line; std::getline(in, line);) ++n;
    return n;
  }
  static ExecuteOptions Slurm() {
    ExecuteOptions o;
    o.slurm = true;
    o.scheduler_arguments = {"--scheduler", "slurm", "--slurm-sbatch", "--qos=long x"};
    o.progress = false;
    return o;
  }
};

TEST(PlanExecuteTest, LocalRunsEachCommandOnceAndResumes) {
  Fixture f;
  ExecuteOptions o;
  o.progress = false;
  auto s = ExecutePlan(f.runs, o);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->finished, 2);
  EXPECT_TRUE(s->failed.empty());
  fs::remove(f.runs[1].table);
  f.runs[0].command = "false";  // Has its table: never run again.
  s = ExecutePlan(f.runs, o);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->finished, 2);
  EXPECT_TRUE(s->failed.empty()) << s->ToString();
  f.runs[1].command = "false";
  fs::remove(f.runs[1].table);
  s = ExecutePlan(f.runs, o);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->failed, std::vector<std::string>{"fp_a"});
}

TEST(PlanExecuteTest, SlurmSubmitsEverythingFirstThenCollects) {
  Fixture f;
  auto s = ExecutePlan(f.runs, Fixture::Slurm());
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->submitted, 2);
  EXPECT_EQ(s->finished, 2);
  EXPECT_TRUE(s->failed.empty()) << s->ToString();
  for (const auto& r : f.runs) {
    EXPECT_EQ(f.Submissions(r), 1) << r.name;
    // The cluster flags reach the sweep, quoted for the shell.
    std::ifstream in(r.table + ".sub");
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "--scheduler slurm --slurm-sbatch --qos=long x --no-wait");
  }
}

TEST(PlanExecuteTest, SlurmNoWaitOnlySubmits) {
  Fixture f;
  ExecuteOptions o = Fixture::Slurm();
  o.wait = false;
  auto s = ExecutePlan(f.runs, o);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->submitted, 2);
  EXPECT_EQ(s->finished, 0);
  EXPECT_TRUE(s->failed.empty());
  // A refused submission (an earlier job still queued) is a failure when not waiting.
  std::ofstream(f.runs[0].table + ".queued") << "";
  s = ExecutePlan(f.runs, o);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->failed, std::vector<std::string>{"baseline"});
}

TEST(PlanExecuteTest, ACancelledJobFailsItsRunAndTheRerunResubmitsOnlyIt) {
  Fixture f;
  std::ofstream(f.runs[1].table + ".cancelled") << "";
  auto s = ExecutePlan(f.runs, Fixture::Slurm());
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->failed, std::vector<std::string>{"fp_a"});
  EXPECT_TRUE(fs::exists(f.runs[0].table));
  EXPECT_FALSE(fs::exists(f.runs[1].table));
  fs::remove(f.runs[1].table + ".cancelled");
  s = ExecutePlan(f.runs, Fixture::Slurm());
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s->failed.empty()) << s->ToString();
  EXPECT_EQ(f.Submissions(f.runs[0]), 1);  // Had its table: not submitted again.
  EXPECT_EQ(f.Submissions(f.runs[1]), 2);
}

TEST(PlanExecuteTest, ARefusedSubmissionIsCollectedWhenWaiting) {
  Fixture f;
  std::ofstream(f.runs[0].table + ".queued") << "";  // Its earlier job is still queued.
  std::ofstream(f.runs[1].table + ".done") << "";    // Every unit has its result already.
  auto s = ExecutePlan(f.runs, Fixture::Slurm());
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s->failed.empty()) << s->ToString();
  EXPECT_EQ(s->finished, 2);
  EXPECT_EQ(f.Submissions(f.runs[0]), 0);
  EXPECT_EQ(f.Submissions(f.runs[1]), 0);
}

TEST(PlanExecuteTest, DryRunSubmitsNothing) {
  Fixture f;
  ExecuteOptions o = Fixture::Slurm();
  o.dry_run = true;
  auto s = ExecutePlan(f.runs, o);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->finished, 0);
  EXPECT_EQ(f.Submissions(f.runs[0]), 0);
  f.runs[0].command.clear();
  EXPECT_FALSE(ExecutePlan(f.runs, o).ok());
}

}  // namespace
}  // namespace soilbin::diagnose
