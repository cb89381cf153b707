// A DEM run killed (SIGKILL) and started again gives the same bytes as an uninterrupted run:
//  - soilbin-dem bin, killed while the shank runs (the prepared bed is its checkpoint, written
//    atomically to the bed cache; the rerun resumes from it): forces, energy and profile tables
//    byte-identical to an uninterrupted run's; and the same with mid-run checkpoints
//    (--checkpoint-every), killed after one was written: the rerun continues from it (on another
//    thread count) to the same bytes, and the checkpoint files are gone at the end;
//  - soilbin-dem sweep, killed after its first condition finished: the rerun keeps that unit,
//    runs the rest and writes a simulation table byte-identical to an uninterrupted sweep's.
// On the smallest bin (tests/data/soil_bin/bin_tiny.yaml, about 3,500 particles; `long`).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"
#include "soilbin/core/file_util.h"
#include "test_util.h"

namespace soilbin {
namespace {

namespace fs = std::filesystem;
using testing::BinaryPath;
using testing::ScratchDir;
using Clock = std::chrono::steady_clock;

std::string Read(const fs::path& p) {
  auto t = ReadFileToString(p);
  return t.ok() ? *t : "<" + t.status().ToString() + ">";
}

// soilbin-dem with `argv`, its output appended to `log` (a rerun adds to the killed run's log).
pid_t Spawn(const std::vector<std::string>& argv, const fs::path& log) {
  return testing::SpawnTool("soilbin-dem", argv, log, testing::LogMode::kAppend);
}
using testing::WaitChild;

// Runs to the end; the wall seconds.
double RunToEnd(const std::vector<std::string>& argv, const fs::path& log) {
  const auto t0 = Clock::now();
  const int rc = WaitChild(Spawn(argv, log));
  EXPECT_EQ(rc, 0) << Read(log);
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Starts the run, waits until `ready()` (or the process ends), then `extra_s` more, and kills it.
// True when it was killed (not finished first).
template <typename Ready>
bool KillWhen(const std::vector<std::string>& argv, const fs::path& log, Ready ready,
              double extra_s) {
  const pid_t pid = Spawn(argv, log);
  int status = 0;
  while (!ready()) {
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(extra_s));
  ::kill(pid, SIGKILL);
  return WaitChild(pid) == 128 + SIGKILL;
}

bool AnyFile(const fs::path& dir, const std::string& ext) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return false;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    if (e.path().extension() == ext) return true;
  return false;
}

// The bed cache of the bin_tiny tests (tests/soil_bin), so the bed is prepared once per build.
fs::path BedCache() {
  return BinaryPath("soilbin-dem").parent_path().parent_path() / "soil_bin_test_beds";
}

std::vector<std::string> BinArgs(const fs::path& out, const fs::path& beds) {
  return {"bin",
          testing::TestDataPath("soil_bin/bin_tiny.yaml").string(),
          "--speed",
          "600",
          "--depth",
          "40",
          "--output-dir",
          out.string(),
          "--bed-cache",
          beds.string(),
          "-q"};
}

TEST(DemResumeTest, BinKilledInTheShankPassThenResumedGivesTheSameBytes) {
  ScratchDir dir;
  // The prepared bed is the run's checkpoint (bed cache, shared with the other bin_tiny tests).
  const double wall = RunToEnd(BinArgs(dir / "a", BedCache()), dir / "a.log");
  ASSERT_TRUE(AnyFile(BedCache(), ".ckpt"));
  // Killed part-way through the shank pass, then run again: it resumes from the bed.
  const auto args = BinArgs(dir / "b", BedCache());
  EXPECT_TRUE(KillWhen(
      args, dir / "b.log", [] { return true; }, 0.25 * wall))
      << "the run finished before its kill; " << Read(dir / "b.log");
  RunToEnd(args, dir / "b.log");
  int compared = 0;
  for (const auto& e : fs::directory_iterator(dir / "a")) {
    if (e.path().extension() != ".csv") continue;
    EXPECT_EQ(Read(e.path()), Read(dir / "b" / e.path().filename())) << e.path().filename();
    ++compared;
  }
  EXPECT_GE(compared, 3);  // forces, energy, profile.

  // Mid-run checkpoints every 0.1 s of wall time: killed a little after the first state was
  // written, then rerun on two threads, which continues from the last state.
  auto c = BinArgs(dir / "c", BedCache());
  c.insert(c.end(), {"--checkpoint-every", "0.1"});
  EXPECT_TRUE(KillWhen(
      c, dir / "c.log", [&] { return fs::exists(dir / "c" / "run_state.json"); }, 0.1 * wall))
      << "the run finished before its kill; " << Read(dir / "c.log");
  ASSERT_TRUE(fs::exists(dir / "c" / "run_state.json"));
  c.insert(c.end(), {"--threads", "2"});
  std::erase(c, std::string("-q"));
  RunToEnd(c, dir / "c.log");
  EXPECT_NE(Read(dir / "c.log").find("resumed at step"), std::string::npos) << Read(dir / "c.log");
  for (const char* f : {"forces.csv", "energy.csv", "profile.csv"})
    EXPECT_EQ(Read(dir / "a" / f), Read(dir / "c" / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "c" / "run_state.json"));
  EXPECT_FALSE(AnyFile(dir / "c", ".ckpt"));
}

TEST(DemResumeTest, SweepKilledAfterItsFirstUnitResumesToTheSameTable) {
  ScratchDir dir;
  ASSERT_TRUE(
      WriteFileAtomically(dir / "conditions.csv", "speed_mm_s,depth_mm\n600,40\n600,25\n").ok());
  const auto args = [&](const std::string& name) {
    return std::vector<std::string>{"sweep",
                                    testing::TestDataPath("soil_bin/bin_tiny.yaml").string(),
                                    "--conditions",
                                    (dir / "conditions.csv").string(),
                                    "--table",
                                    (dir / (name + ".csv")).string(),
                                    "--bed-cache",
                                    (dir / "beds").string(),
                                    "--max-parallel",
                                    "1",
                                    "-q"};
  };
  RunToEnd(args("a"), dir / "a.log");
  const fs::path state = dir / "b_sweep";
  const bool killed = KillWhen(
      args("b"), dir / "b.log",
      [&] {
        std::error_code ec;
        for (const auto& e : fs::recursive_directory_iterator(state, ec))
          if (e.path().filename() == "result.json") return true;
        return false;
      },
      0.0);
  EXPECT_TRUE(killed) << Read(dir / "b.log");
  EXPECT_FALSE(fs::exists(dir / "b.csv"));  // No table from a sweep that did not finish.
  RunToEnd(args("b"), dir / "b.log");
  EXPECT_EQ(Read(dir / "a.csv"), Read(dir / "b.csv"));
  // The rerun kept the finished unit.
  const std::string summary = Read(state / "sweep_summary.json");
  EXPECT_NE(summary.find("\"reused\": 1"), std::string::npos) << summary;
}

}  // namespace
}  // namespace soilbin
