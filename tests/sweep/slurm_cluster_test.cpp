// `soilbin-dem sweep --scheduler slurm` on real daemons (scripts/slurm-local: munged, slurmctld,
// slurmd on this machine; the ctest fixture `slurm` starts and stops them and sets SLURM_CONF).
// The smallest useful bin (tests/data/soil_bin/bin_tiny.yaml) over two conditions: the local
// run's table, then the same sweep as a job array with one task cancelled by scancel, the
// assembly that reports the missing unit, the rerun that resubmits only that unit, and the
// table byte-identical to the local one; a diagnosis plan executed as job arrays (one sweep's job
// cancelled, the rerun resubmitting only that sweep); and a sequential calibration whose rounds
// are job arrays.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "soilbin/core/file_util.h"
#include "soilbin/core/process.h"
#include "test_util.h"

namespace soilbin {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string Read(const fs::path& p) {
  auto t = ReadFileToString(p);
  SOILBIN_CHECK(t.ok()) << t.status().ToString();
  return *t;
}

fs::path BedCache() {
  return testing::BinaryPath("soilbin-dem").parent_path().parent_path() / "soil_bin_test_beds";
}

std::string Sweep(const fs::path& conditions, const fs::path& table, const std::string& extra) {
  return testing::BinaryPath("soilbin-dem").string() + " sweep " +
         testing::TestDataPath("soil_bin/bin_tiny.yaml").string() + " --conditions " +
         conditions.string() + " --table " + table.string() + " --bed-cache " +
         BedCache().string() + " -q" + extra;
}

// Waits until the job has left the queue (at most `limit`).
bool WaitForQueue(const std::string& job, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    auto q = RunProcess({"squeue", "--noheader", "--jobs", job, "--format", "%i"});
    if (q.ok() && q->ok() && q->stdout_text.find_first_not_of(" \n") == std::string::npos) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  return false;
}

TEST(SlurmClusterTest, ACancelledTaskIsResubmittedAndTheTableIsTheLocalOne) {
  ASSERT_NE(std::getenv("SLURM_CONF"), nullptr) << "the ctest fixture `slurm` sets SLURM_CONF";
  testing::ScratchDir dir;
  const fs::path cond = dir / "conditions.csv";
  ASSERT_TRUE(WriteFileAtomically(cond, "speed_mm_s,depth_mm\n600,40\n600,25\n").ok());

  std::string out;
  const fs::path local = dir / "local" / "table.csv";
  ASSERT_EQ(testing::RunCommand(Sweep(cond, local, ""), &out), 0) << out;

  // The array: two tasks, one at a time (%1), so that the second is still pending when it is
  // cancelled.
  const fs::path table = dir / "slurm" / "table.csv";
  const std::string slurm = Sweep(cond, table, " --scheduler slurm --slurm-max-concurrent 1");
  ASSERT_EQ(testing::RunCommand(slurm + " --no-wait", &out), 0) << out;
  const fs::path job_dir = dir / "slurm" / "table_sweep" / "slurm";
  const json job = json::parse(Read(job_dir / "job.json"));
  const std::string id = job["job_id"].get<std::string>();
  EXPECT_EQ(job["tasks"], 2);
  EXPECT_FALSE(fs::exists(table));  // Not assembled yet.
  auto cancel = RunProcess({"scancel", id + "_1"});
  ASSERT_TRUE(cancel.ok() && cancel->ok()) << (cancel.ok() ? cancel->Describe() : "");
  ASSERT_TRUE(WaitForQueue(id, std::chrono::seconds(240))) << "job " << id << " still queued";

  // One unit has its result, the cancelled task's has none.
  int results = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "slurm" / "table_sweep" / "state")) {
    results += e.path().filename() == "result.json";
  }
  EXPECT_EQ(results, 1);
  const std::string task0_log = job_dir / "logs" / (id + "_0.out");
  EXPECT_TRUE(fs::exists(task0_log));

  // A dry run now would submit one task: the unit without a result.
  ASSERT_EQ(testing::RunCommand(slurm + " --dry-run", &out), 0) << out;
  EXPECT_NE(out.find("#SBATCH --array=0-0%1\n"), std::string::npos) << out;

  // The rerun waits for nothing, resubmits the one unit without a result, assembles the table.
  ASSERT_EQ(testing::RunCommand(slurm, &out), 0) << out;
  const json again = json::parse(Read(job_dir / "job.json"));
  EXPECT_NE(again["job_id"].get<std::string>(), id);
  EXPECT_EQ(again["tasks"], 1);
  ASSERT_TRUE(fs::exists(table));
  EXPECT_EQ(Read(table), Read(local));

  // A third run finds every unit done: nothing is submitted, the table is rewritten the same.
  ASSERT_EQ(testing::RunCommand(slurm + " --dry-run", &out), 0) << out;
  EXPECT_NE(out.find("nothing to submit"), std::string::npos) << out;
}

// soilbin-diagnose plan --execute --scheduler slurm: the plan's two sweeps (baseline and one
// fingerprint, one condition of the tiny bin each) submitted as two job arrays with --no-wait, the
// fingerprint's job cancelled, then the same command without --no-wait: the baseline's job is
// collected (not resubmitted), the fingerprint's unit resubmitted alone, and both tables are
// byte-identical to a local execute's.
TEST(SlurmClusterTest, APlanExecutedOnSlurmGivesTheLocalTables) {
  ASSERT_NE(std::getenv("SLURM_CONF"), nullptr) << "the ctest fixture `slurm` sets SLURM_CONF";
  testing::ScratchDir dir;
  ASSERT_TRUE(WriteFileAtomically(dir / "experiment.csv",
                                  "speed_mm_s,depth_mm,draft_N_mean,draft_N_sd,draft_N_n\n"
                                  "600,40,20,2,3\n")
                  .ok());
  const std::string sweep = testing::BinaryPath("soilbin-dem").string() +
                            " sweep {scenario} --conditions {conditions} --seed {seed} "
                            "--effect-override {override} --table {table} --bed-cache " +
                            BedCache().string() + " -q";
  const std::string manifest =
      R"({"factors": ["speed_mm_s", "depth_mm"], "outputs": ["draft_N"],
 "experiment": "experiment.csv", "baseline": "plan/baseline.csv",
 "baseline_scenario": ")" +
      testing::TestDataPath("soil_bin/bin_tiny.yaml").string() + R"(",
 "candidates": [{"name": "tool_adhesion", "effect": "tool_adhesion", "pair": "particle-tool",
   "parameter": "adhesion_stress", "unit": "Pa", "baseline_value": 0.0,
   "reference_value": 5000.0, "table": "plan/fp_tool_adhesion.csv"}],
 "command_template": ")" +
      sweep + "\"}\n";
  ASSERT_TRUE(WriteFileAtomically(dir / "manifest.json", manifest).ok());
  auto plan = [&](const std::string& out, const std::string& extra) {
    return testing::BinaryPath("soilbin-diagnose").string() + " plan --manifest " +
           (dir / "manifest.json").string() + " --seeds 0 --execute -q --out-dir " +
           (dir / out).string() + extra;
  };
  const char* kTables[] = {"baseline.csv", "fp_tool_adhesion.csv"};
  std::string out;
  ASSERT_EQ(testing::RunCommand(plan("local", ""), &out), 0) << out;

  // A dry run prints each sweep's batch script and submits nothing.
  ASSERT_EQ(testing::RunCommand(plan("slurm", " --scheduler slurm --dry-run"), &out), 0) << out;
  EXPECT_NE(out.find("#SBATCH --array=0-0"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "slurm" / "baseline_sweep" / "slurm" / "job.json"));

  ASSERT_EQ(testing::RunCommand(plan("slurm", " --scheduler slurm --no-wait"), &out), 0) << out;
  auto job_of = [&](const std::string& run) {
    return json::parse(Read(dir / "slurm" / (run + "_sweep") / "slurm" / "job.json"))["job_id"]
        .get<std::string>();
  };
  const std::string baseline_job = job_of("baseline"), fp_job = job_of("fp_tool_adhesion");
  EXPECT_NE(baseline_job, fp_job);
  for (const char* t : kTables) EXPECT_FALSE(fs::exists(dir / "slurm" / t)) << t;
  auto cancel = RunProcess({"scancel", fp_job});
  ASSERT_TRUE(cancel.ok() && cancel->ok()) << (cancel.ok() ? cancel->Describe() : "");
  ASSERT_TRUE(WaitForQueue(fp_job, std::chrono::seconds(240))) << "job " << fp_job;

  // The rerun: the baseline's job collected as it is, the fingerprint's unit resubmitted.
  ASSERT_EQ(testing::RunCommand(plan("slurm", " --scheduler slurm"), &out), 0) << out;
  EXPECT_EQ(job_of("baseline"), baseline_job);
  EXPECT_NE(job_of("fp_tool_adhesion"), fp_job);
  for (const char* t : kTables) {
    ASSERT_TRUE(fs::exists(dir / "slurm" / t)) << t << "\n" << out;
    EXPECT_EQ(Read(dir / "slurm" / t), Read(dir / "local" / t)) << t;
  }
}

// soilbin-calibrate sequential with every batch of DEM runs as a job array: the second round's
// tasks replay the first round from its stored results, so the rounds' choices, the runs table,
// the verification and the calibrated soil model are byte-identical to a local calibration.
// (One free parameter, the reduced confined-compression test, 2 + 2 runs: tests/calib's
// dem_calibration_test setting.)
TEST(SlurmClusterTest, ASequentialCalibrationOnSlurmIsTheLocalOne) {
  ASSERT_NE(std::getenv("SLURM_CONF"), nullptr) << "the ctest fixture `slurm` sets SLURM_CONF";
  testing::ScratchDir dir;
  const std::string file = "name: dem_e2e\nsoil_model: " +
                           testing::SampleDataPath("calibration/soil_model.yaml").string() +
                           R"(
tolerance: 0.10
max_parallel: 2
parameters:
  - {name: static_friction, unit: "-", low: 0.10, high: 0.60,
     maps_to: {kind: pair_friction, pair: [soil, soil]}}
tests:
  - {name: compression}
targets:
  - {name: compaction_energy_J, unit: J, test: compression, measured: 0.030}
sequential: {initial_runs: 2, max_runs: 4, batch_size: 2}
)";
  ASSERT_TRUE(WriteFileAtomically(dir / "calibration.yaml", file).ok());
  auto command = [&](const std::string& out, const std::string& extra) {
    return testing::BinaryPath("soilbin-calibrate").string() + " sequential -c " +
           (dir / "calibration.yaml").string() + " -o " + (dir / out).string() +
           " -q --no-figures" + extra;
  };
  std::string out;
  ASSERT_EQ(testing::RunCommand(command("local", ""), &out), 0) << out;
  ASSERT_EQ(testing::RunCommand(command("slurm", " --scheduler slurm"), &out), 0) << out;
  // Two rounds, two job arrays.
  EXPECT_TRUE(fs::exists(dir / "slurm" / "dem_runs" / "slurm" / "batch_0" / "job.json"));
  EXPECT_TRUE(fs::exists(dir / "slurm" / "dem_runs" / "slurm" / "batch_1" / "job.json"));
  for (const char* f : {"sequential_runs.csv", "sequential_verification.csv",
                        "sequential_soil_model.yaml", "sequential_parameters.json"}) {
    EXPECT_EQ(Read(dir / "slurm" / f), Read(dir / "local" / f)) << f;
  }
  // Everything is stored now: a dry run has nothing to print but the results.
  ASSERT_EQ(testing::RunCommand(command("slurm", " --scheduler slurm --dry-run"), &out), 0) << out;
  EXPECT_EQ(out.find("#SBATCH"), std::string::npos) << out;
}

}  // namespace
}  // namespace soilbin
