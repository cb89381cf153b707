// `soilbin-dem sweep` driven as soilbin-diagnose drives it (a bin file, --conditions, --seed,
// --effect-override, --table, --bed-cache), on the smallest useful bed
// (tests/data/soil_bin/bin_tiny.yaml, about 3,500 particles): resuming, the baseline override,
// no stale reuse under another override, the physical direction of an effect, and a failed
// condition. The bed (seed 7, the physics file's own) is cached under the build tree and shared
// with soil_bin_long_test (tests/soil_bin/bin_physics_long_test.cpp).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "soilbin/core/file_util.h"
#include "soilbin/core/sha256.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/soil_bin/soil_bin.h"
#include "test_util.h"

namespace soilbin::soil_bin {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path BedCache() {
  return testing::BinaryPath("soilbin-dem").parent_path().parent_path() / "soil_bin_test_beds";
}

std::string Read(const fs::path& p) {
  auto t = ReadFileToString(p);
  SOILBIN_CHECK(t.ok()) << t.status().ToString();
  return *t;
}

json Summary(const fs::path& out) { return json::parse(Read(out / "sweep_summary.json")); }

// draft_N per row of a simulation table.
std::vector<double> Drafts(const fs::path& table) {
  auto t = io::ReadCsvFile(table);
  SOILBIN_CHECK(t.ok()) << t.status().ToString();
  const std::size_t c = *t->ColumnIndex("draft_N");
  std::vector<double> d;
  for (std::size_t r = 0; r < t->num_rows(); ++r) d.push_back(*t->Number(r, c));
  return d;
}

// The diagnosis' command template, filled in:
//   soilbin-dem sweep BIN.yaml --conditions {conditions} --seed {seed}
//                     --effect-override {override} --table {table} --bed-cache DIR -q
std::string Command(const fs::path& conditions, int seed, const fs::path& override_file,
                    const fs::path& table, const std::string& extra = "") {
  return testing::BinaryPath("soilbin-dem").string() + " sweep " +
         testing::TestDataPath("soil_bin/bin_tiny.yaml").string() + " --conditions " +
         conditions.string() + " --seed " + std::to_string(seed) +
         (override_file.empty() ? "" : " --effect-override " + override_file.string()) +
         " --table " + table.string() + " --bed-cache " + BedCache().string() + " -q" + extra;
}

constexpr char kBaselineOverride[] =
    "{\n  \"format\": \"soilbin-effect-override/1\",\n  \"status\": \"baseline\",\n"
    "  \"effects\": []\n}\n";

TEST(SweepFlagsDemTest, DiagnosisCommandResumesAndAppliesTheOverride) {
  testing::ScratchDir dir;
  // Two conditions in the diagnosis' order (deeper first, to see that the order is kept).
  const fs::path cond = dir / "conditions.csv";
  ASSERT_TRUE(WriteFileAtomically(cond, "speed_mm_s,depth_mm\n600,40\n600,25\n").ok());
  const fs::path base_ovr = dir / "override_baseline.json";
  ASSERT_TRUE(WriteFileAtomically(base_ovr, kBaselineOverride).ok());
  // Soil cohesion: the failure wedge ahead of the tool gains strength, and the passive
  // resistance a cohesion term (McKyes: F = w (gamma d^2 N_gamma + c d N_c + ...)), so the draft
  // rises. k = 2e5 J/m3 over the contact area pi R* delta (~1e-6 m2 for 12 mm particles under
  // ~1 N) holds about 0.2 N per contact, ten particle weights.
  const fs::path coh_ovr = dir / "override_linear_cohesion.json";
  ASSERT_TRUE(WriteFileAtomically(
                  coh_ovr,
                  "{\"format\": \"soilbin-effect-override/1\", \"status\": "
                  "\"fingerprint\", \"effects\": [{\"name\": \"linear_cohesion\", "
                  "\"effect\": \"linear_cohesion\", \"pair\": \"particle-particle\", "
                  "\"parameter\": \"energy_density\", \"unit\": \"J/m3\", \"value\": 2e5}]}")
                  .ok());
  auto settings = LoadBinFile(testing::TestDataPath("soil_bin/bin_tiny.yaml"));
  ASSERT_TRUE(settings.ok());
  ASSERT_EQ(settings->physics.seed, 7u);

  // 1. The baseline run.
  const fs::path base = dir / "baseline.csv";
  std::string out;
  ASSERT_EQ(testing::RunCommand(Command(cond, 7, base_ovr, base), &out), 0) << out;
  const fs::path state = dir / "baseline_sweep";  // The default output folder of --table.
  json s = Summary(state);
  EXPECT_EQ(s["variants"][0]["ran"], 2) << s.dump(2);
  EXPECT_EQ(s["seed"], 7);
  EXPECT_EQ(s["bed"]["hash"], fmt::format("{:016x}", BedHash(*settings)));
  EXPECT_EQ(s["effect_override"]["sha256"], Sha256Hex(kBaselineOverride));
  EXPECT_TRUE(s["effect_override"]["effects"].empty());
  EXPECT_EQ(s["scenario_kind"], "soil-bin file");
  const std::string table = Read(base);
  EXPECT_EQ(table, Read(state / "baseline.csv"));
  auto t = io::ParseCsv(table, "baseline.csv");
  ASSERT_TRUE(t.ok());
  ASSERT_EQ(t->num_rows(), 2u);
  EXPECT_EQ(t->header()[0], "speed_mm_s");
  EXPECT_EQ(t->header()[1], "depth_mm");
  EXPECT_EQ(t->cell(0, 0), "600");
  EXPECT_EQ(t->cell(0, 1), "40");
  EXPECT_EQ(t->cell(1, 1), "25");
  const auto d0 = Drafts(base);
  ASSERT_TRUE(d0[0] > 0 && d0[1] > 0) << table;

  // 2. The same command again: every unit and the bed reused, the table byte for byte.
  ASSERT_TRUE(fs::remove(base));
  ASSERT_EQ(testing::RunCommand(Command(cond, 7, base_ovr, base), &out), 0) << out;
  s = Summary(state);
  EXPECT_EQ(s["variants"][0]["reused"], 2) << s.dump(2);
  EXPECT_EQ(s["variants"][0]["ran"], 0);
  EXPECT_TRUE(s["bed"]["reused"]);
  EXPECT_EQ(Read(base), table);

  // 3. No override at all is the baseline override: the same fingerprint, the same table.
  const fs::path plain = dir / "plain.csv";
  ASSERT_EQ(
      testing::RunCommand(Command(cond, 7, {}, plain, " --output-dir " + state.string()), &out), 0)
      << out;
  s = Summary(state);
  EXPECT_EQ(s["variants"][0]["reused"], 2) << s.dump(2);
  EXPECT_TRUE(s["effect_override"].is_null());
  EXPECT_EQ(Read(plain), table);
  const std::string base_fingerprint = s["variants"][0]["fingerprint"];

  // 4. Another override in the same folder: a new fingerprint, nothing stale reused.
  const fs::path coh = dir / "fp_linear_cohesion.csv";
  ASSERT_EQ(
      testing::RunCommand(Command(cond, 7, coh_ovr, coh, " --output-dir " + state.string()), &out),
      0)
      << out;
  s = Summary(state);
  EXPECT_EQ(s["variants"][0]["ran"], 2) << s.dump(2);
  EXPECT_EQ(s["variants"][0]["reused"], 0);
  EXPECT_NE(s["variants"][0]["fingerprint"], base_fingerprint);
  ASSERT_EQ(s["effect_override"]["effects"].size(), 1u);
  EXPECT_EQ(s["effect_override"]["effects"][0]["value"], 2e5);
  const auto d1 = Drafts(coh);
  ASSERT_EQ(d1.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    // At least 20 % more draft at both conditions (measured: +46 % and +50 %; the same bed, so
    // the difference is the effect, not a new packing).
    EXPECT_GT(d1[k], 1.2 * d0[k]) << "condition " << k << ": baseline " << d0[k] << " N, cohesion "
                                  << d1[k] << " N";
  }
  // ... and its rerun reuses both.
  ASSERT_EQ(
      testing::RunCommand(Command(cond, 7, coh_ovr, coh, " --output-dir " + state.string()), &out),
      0)
      << out;
  EXPECT_EQ(Summary(state)["variants"][0]["reused"], 2);
}

TEST(SweepFlagsDemTest, AFailedConditionGivesExitOneAfterTheOthersRan) {
  testing::ScratchDir dir;
  // 85 mm does not fit the tiny bed (about 80 mm deep): that unit fails, the other runs.
  const fs::path cond = dir / "conditions.csv";
  ASSERT_TRUE(WriteFileAtomically(cond, "speed_mm_s,depth_mm\n600,85\n600,25\n").ok());
  const fs::path table = dir / "run.csv";
  std::string out;
  const std::string cmd = Command(cond, 7, {}, table);
  EXPECT_EQ(testing::RunCommand(cmd, &out), 1) << out;
  EXPECT_NE(out.find("baseline_v600_d85"), std::string::npos) << out;
  EXPECT_NE(out.find("does not fit the bed"), std::string::npos) << out;
  // An incomplete table is not written (the diagnosis takes an existing table as done), the
  // output folder's own table has the condition that ran.
  EXPECT_FALSE(fs::exists(table));
  json s = Summary(dir / "run_sweep");
  EXPECT_EQ(s["variants"][0]["ran"], 2) << s.dump(2);  // A failed unit counts as run.
  EXPECT_EQ(s["variants"][0]["failed"], 1);
  EXPECT_EQ(Drafts(dir / "run_sweep" / "baseline.csv").size(), 1u);
  // The rerun retries the failed unit only.
  EXPECT_EQ(testing::RunCommand(cmd, &out), 1) << out;
  s = Summary(dir / "run_sweep");
  EXPECT_EQ(s["variants"][0]["reused"], 1) << s.dump(2);
  EXPECT_EQ(s["variants"][0]["failed"], 1);
}

}  // namespace
}  // namespace soilbin::soil_bin
