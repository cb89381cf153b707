#include "soilbin/sweep/sweep.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <set>
#include <thread>

#include "soilbin/core/file_util.h"
#include "test_util.h"

namespace soilbin::sweep {
namespace {

std::vector<Unit> Grid() {
  std::vector<Unit> units;
  for (double v : {350.0, 400.0, 450.0}) {
    for (double d : {100.0, 150.0}) {
      std::vector<std::pair<std::string, double>> values = {{"speed_mm_s", v}, {"depth_mm", d}};
      units.push_back({MakeUnitId(values, {"v", "d"}), values});
    }
  }
  return units;
}

// A cheap stand-in for a DEM run: draft = 0.01 v d (deterministic), counts its calls.
struct FakeModel {
  std::atomic<int> calls{0};
  std::set<std::string> fail;  // Ids that fail.
  std::set<std::string> throw_ids;
  Result<UnitResult> operator()(const Unit& u, const std::filesystem::path& dir) {
    ++calls;
    EXPECT_TRUE(std::filesystem::is_directory(dir));
    EXPECT_EQ(dir.filename().string(), u.id);
    if (fail.count(u.id)) return DataError("no steady window in " + u.id);
    if (throw_ids.count(u.id)) throw std::runtime_error("boom");
    UnitResult r;
    r.outputs = {{"draft_N", 0.01 * Get(u.values, "speed_mm_s") * Get(u.values, "depth_mm")},
                 {"ratio", 1.0 / 3.0}};
    return r;
  }
};

UnitFunction Bind(FakeModel* m) {
  return [m](const Unit& u, const std::filesystem::path& dir) { return (*m)(u, dir); };
}

TEST(SweepTest, MakeUnitIdIsReadableAndValid) {
  EXPECT_EQ(MakeUnitId({{"speed_mm_s", 450}, {"depth_mm", 150}}, {"v", "d"}), "v450_d150");
  const std::string id = MakeUnitId({{"speed_mm_s", 450.5}, {"x", -2}}, {"v"});
  EXPECT_EQ(id, "v450.5_x-2");
  EXPECT_TRUE(IsValidUnitId(id));
  EXPECT_FALSE(IsValidUnitId(""));
  EXPECT_FALSE(IsValidUnitId(".."));
  EXPECT_FALSE(IsValidUnitId("a/b"));
  EXPECT_FALSE(IsValidUnitId("a b"));
}

TEST(SweepTest, RunsEveryUnitThenResumesWithoutRerunning) {
  testing::ScratchDir dir;
  FakeModel model;
  SweepOptions o;
  o.state_directory = dir / "state";
  o.fingerprint = "abc";
  o.progress = false;
  o.max_parallel = 3;
  const auto units = Grid();
  auto s = RunSweep(units, Bind(&model), o);
  SOILBIN_ASSERT_OK(s.status());
  EXPECT_EQ(s->units, 6);
  EXPECT_EQ(s->ran, 6);
  EXPECT_EQ(s->reused, 0);
  EXPECT_EQ(s->failed, 0);
  EXPECT_EQ(model.calls.load(), 6);
  ASSERT_EQ(s->results.size(), 6u);
  for (std::size_t i = 0; i < units.size(); ++i) {
    EXPECT_EQ(s->results[i].id, units[i].id);  // Unit order, whatever finished first.
    EXPECT_EQ(s->results[i].values, units[i].values);
    EXPECT_GT(s->results[i].wall_seconds, 0.0);
  }
  EXPECT_TRUE(std::filesystem::exists(o.state_directory / "units.json"));
  EXPECT_TRUE(std::filesystem::exists(o.state_directory / "v450_d150" / "result.json"));

  // Second run: nothing recomputed, identical results (values and outputs bit-for-bit).
  auto again = RunSweep(units, Bind(&model), o);
  SOILBIN_ASSERT_OK(again.status());
  EXPECT_EQ(model.calls.load(), 6);
  EXPECT_EQ(again->reused, 6);
  EXPECT_EQ(again->ran, 0);
  for (std::size_t i = 0; i < units.size(); ++i) {
    EXPECT_EQ(again->results[i].outputs, s->results[i].outputs);
  }
}

TEST(SweepTest, InterruptedSweepRunsOnlyTheMissingUnits) {
  testing::ScratchDir dir;
  FakeModel model;
  SweepOptions o;
  o.state_directory = dir / "state";
  o.fingerprint = "abc";
  o.progress = false;
  auto units = Grid();
  // First "session" finished only the first two units.
  std::vector<Unit> first(units.begin(), units.begin() + 2);
  SOILBIN_ASSERT_OK(RunSweep(first, Bind(&model), o).status());
  // A half-written (corrupt) result of a third unit, as a kill during a non-atomic write leaves.
  SOILBIN_ASSERT_OK(WriteFileAtomically(o.state_directory / units[2].id / "result.json", "{\"id"));
  model.calls = 0;
  auto s = RunSweep(units, Bind(&model), o);
  SOILBIN_ASSERT_OK(s.status());
  EXPECT_EQ(model.calls.load(), 4);
  EXPECT_EQ(s->reused, 2);
  EXPECT_EQ(s->ran, 4);
  EXPECT_EQ(s->results.size(), 6u);
}

TEST(SweepTest, FingerprintChangeRerunsAndValueChangeRerunsThatUnit) {
  testing::ScratchDir dir;
  FakeModel model;
  SweepOptions o;
  o.state_directory = dir / "state";
  o.fingerprint = "scenario-1";
  o.progress = false;
  auto units = Grid();
  SOILBIN_ASSERT_OK(RunSweep(units, Bind(&model), o).status());
  o.fingerprint = "scenario-2";
  model.calls = 0;
  auto s = RunSweep(units, Bind(&model), o);
  SOILBIN_ASSERT_OK(s.status());
  EXPECT_EQ(model.calls.load(), 6);
  EXPECT_EQ(s->reused, 0);
  // Same id, other values: that unit only.
  units[0].values[0].second = 351;
  model.calls = 0;
  s = RunSweep(units, Bind(&model), o);
  SOILBIN_ASSERT_OK(s.status());
  EXPECT_EQ(model.calls.load(), 1);
  EXPECT_EQ(s->reused, 5);
  testing::ExpectClose(s->results[0].outputs[0].second, 0.01 * 351 * 100, 1e-9);
}

TEST(SweepTest, FailedUnitIsReportedOthersGoOnAndItIsRetriedLater) {
  testing::ScratchDir dir;
  FakeModel model;
  model.fail = {"v400_d100"};
  model.throw_ids = {"v450_d150"};
  SweepOptions o;
  o.state_directory = dir / "state";
  o.fingerprint = "f";
  o.progress = false;
  o.max_parallel = 2;
  const auto units = Grid();
  auto s = RunSweep(units, Bind(&model), o);
  SOILBIN_ASSERT_OK(s.status());
  EXPECT_EQ(s->failed, 2);
  EXPECT_EQ(s->results.size(), 4u);
  ASSERT_EQ(s->failures.size(), 2u);
  EXPECT_EQ(s->failures[0].first, "v400_d100");
  EXPECT_NE(s->failures[0].second.find("no steady window"), std::string::npos);
  EXPECT_EQ(s->failures[1].first, "v450_d150");
  EXPECT_NE(s->failures[1].second.find("boom"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(o.state_directory / "v400_d100" / "failure.json"));
  // Fixed: only the two failed units run again.
  model.fail.clear();
  model.throw_ids.clear();
  model.calls = 0;
  s = RunSweep(units, Bind(&model), o);
  SOILBIN_ASSERT_OK(s.status());
  EXPECT_EQ(model.calls.load(), 2);
  EXPECT_EQ(s->failed, 0);
  EXPECT_FALSE(std::filesystem::exists(o.state_directory / "v400_d100" / "failure.json"));
}

TEST(SweepTest, TableIsIdenticalForAnyParallelismAndAfterResume) {
  testing::ScratchDir dir;
  std::string tables[3];
  const auto units = Grid();
  for (int k = 0; k < 3; ++k) {
    FakeModel model;
    SweepOptions o;
    o.state_directory = dir / ("state" + std::to_string(k));
    o.fingerprint = "f";
    o.progress = false;
    o.max_parallel = k == 0 ? 1 : 4;
    auto s = RunSweep(units, Bind(&model), o);
    SOILBIN_ASSERT_OK(s.status());
    if (k == 2) {  // Resumed: every result read back from disk.
      s = RunSweep(units, Bind(&model), o);
      SOILBIN_ASSERT_OK(s.status());
      EXPECT_EQ(s->reused, 6);
    }
    const auto csv = dir / ("t" + std::to_string(k) + ".csv");
    SOILBIN_ASSERT_OK(WriteSweepTable(*s, csv));
    auto text = ReadFileToString(csv);
    SOILBIN_ASSERT_OK(text.status());
    tables[k] = *text;
  }
  EXPECT_EQ(tables[0], tables[1]);
  EXPECT_EQ(tables[0], tables[2]);
  EXPECT_EQ(tables[0].substr(0, tables[0].find('\n')), "speed_mm_s,depth_mm,draft_N,ratio");
  // Round-trip digits: 1/3 survives the JSON store exactly.
  EXPECT_NE(tables[0].find("350,100,350,0.3333333333333333\n"), std::string::npos) << tables[0];
}

TEST(SweepTest, RejectsBadUnitsAndOptions) {
  testing::ScratchDir dir;
  FakeModel model;
  SweepOptions o;
  o.progress = false;
  EXPECT_FALSE(RunSweep(Grid(), Bind(&model), o).ok());  // No state directory.
  o.state_directory = dir / "s";
  auto units = Grid();
  units[1].id = units[0].id;
  auto s = RunSweep(units, Bind(&model), o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("twice"), std::string::npos);
  units[1].id = "bad/id";
  EXPECT_FALSE(RunSweep(units, Bind(&model), o).ok());
  EXPECT_EQ(model.calls.load(), 0);
}

TEST(SweepTest, ThreadsPerUnitNeverBelowOne) {
  EXPECT_GE(RecommendedThreadsPerUnit(1), 1);
  EXPECT_EQ(RecommendedThreadsPerUnit(100000), 1);
  SweepOptions o;
  o.state_directory = "x";
  o.max_parallel = 8;
  EXPECT_EQ(EffectiveParallelism(o, 3), 3);
  EXPECT_EQ(EffectiveParallelism(o, 0), 1);
}

}  // namespace
}  // namespace soilbin::sweep
