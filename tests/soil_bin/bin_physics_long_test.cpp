// The virtual soil bin on the smallest useful bed (tests/data/soil_bin/bin_tiny.yaml, about
// 3,500 particles of 12 mm): bed density, steady-draft wiring, soil-mechanics trends, the domain
// check, and the sweep CLI's resume. Every test case runs in its own process (ctest), so the
// bed is cached under the build tree by its hash and prepared once for all of them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "soilbin/core/file_util.h"
#include "soilbin/signal/steady_state.h"
#include "soilbin/soil_bin/soil_bin.h"
#include "soilbin/soil_bin/sweep_file.h"
#include "test_util.h"

namespace soilbin::soil_bin {
namespace {

class SoilBinPhysicsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir();
    auto s = LoadBinFile(testing::TestDataPath("soil_bin/bin_tiny.yaml"));
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    settings_ = new BinSettings(*s);
    auto bed = PrepareBed(*settings_, BedCache());
    ASSERT_TRUE(bed.ok()) << bed.status().ToString();
    bed_ = new BedSummary(*bed);
  }
  static void TearDownTestSuite() {
    delete bed_;
    delete settings_;
    delete dir_;
  }
  static std::filesystem::path BedCache() {
    return testing::BinaryPath("soilbin-dem").parent_path().parent_path() / "soil_bin_test_beds";
  }
  static const BinRunSummary& Run(double speed, double depth) {
    static std::map<std::pair<double, double>, BinRunSummary> cache;
    auto key = std::make_pair(speed, depth);
    if (!cache.count(key)) {
      auto r = RunBin(
          *settings_, *bed_, {speed, depth},
          dir_->path() / ("run_" + std::to_string(int(speed)) + "_" + std::to_string(int(depth))));
      EXPECT_TRUE(r.ok()) << r.status().ToString();
      if (r.ok()) cache[key] = *r;
    }
    return cache[key];
  }
  static testing::ScratchDir* dir_;
  static BinSettings* settings_;
  static BedSummary* bed_;
};
testing::ScratchDir* SoilBinPhysicsTest::dir_ = nullptr;
BinSettings* SoilBinPhysicsTest::settings_ = nullptr;
BedSummary* SoilBinPhysicsTest::bed_ = nullptr;

TEST_F(SoilBinPhysicsTest, BedReachesTheTargetBulkDensity) {
  // Bulk density = particle mass / (L W H_s), recomputed here from the stored particles.
  auto ps = dem::ReadCheckpointParticles(bed_->checkpoint);
  ASSERT_TRUE(ps.ok()) << ps.status().ToString();
  double mass = 0;
  for (const auto& p : *ps) mass += 2177.0 * 4.0 / 3.0 * M_PI * std::pow(p.radius, 3);
  testing::ExpectClose(bed_->particle_mass, mass, 0, 1e-9);
  const double rho = mass / (settings_->length * settings_->width * bed_->surface_height);
  testing::ExpectClose(bed_->bulk_density, rho, 0, 1e-9);
  testing::ExpectClose(bed_->bulk_density, 1340.0, 0, settings_->density_tolerance);
  testing::ExpectClose(bed_->porosity, 1.0 - bed_->bulk_density / 2177.0, 1e-12);
  EXPECT_TRUE(bed_->warning.empty()) << bed_->warning;
  // The bed is at rest against the tool speeds (150-600 mm/s): mean speed below 2 mm/s, about 1 %
  // of the slowest tool (a few surface rattlers may still move at ~1 cm/s).
  double mean_speed = 0;
  for (const auto& p : *ps) mean_speed += p.velocity.norm() / static_cast<double>(ps->size());
  EXPECT_LT(mean_speed, 2e-3);
  // Reused, not rebuilt, for the next condition.
  auto again = PrepareBed(*settings_, BedCache());
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again->reused);
  EXPECT_EQ(again->bed_hash, bed_->bed_hash);
  EXPECT_EQ(again->bulk_density, bed_->bulk_density);
}

TEST_F(SoilBinPhysicsTest, SteadyDraftIsTheLabRoutineOnTheWrittenTrace) {
  const BinRunSummary& r = Run(450, 25);
  ASSERT_TRUE(r.steady_found) << r.steady_reason;
  auto trace = ReadForceTrace(dir_->path() / "run_450_25" / "forces.csv");
  ASSERT_TRUE(trace.ok()) << trace.status().ToString();
  auto lab = signal::FindSteadyState(trace->time_s, trace->draft_N, settings_->steady);
  ASSERT_TRUE(lab.ok());
  ASSERT_TRUE(lab->found);
  EXPECT_EQ(lab->mean, r.draft_N);
  EXPECT_EQ(lab->start_s, r.steady_start_s);
  EXPECT_EQ(lab->end_s, r.steady_end_s);
  // The mean is over the window's samples that are not spikes. How far it lies from the
  // window's plain mean depends on the run's spikes, and on this coarse bed's wedge cycles the
  // lab's spike rejection sets aside many (54 of 90 samples in the realisation of 2026-12-25,
  // the draft 15 % below the plain mean; within 10 % in the one before; docs/soil-bin.md §2),
  // so that is reported, not checked.
  EXPECT_EQ(lab->samples_used + lab->spikes_in_window, lab->window_samples);
  EXPECT_GT(lab->samples_used, 0u);
  std::printf("steady window: %zu samples, %zu spikes\n", lab->window_samples,
              lab->spikes_in_window);
  EXPECT_GT(r.draft_N, 0);
}

TEST_F(SoilBinPhysicsTest, DraftAndRuptureRiseWithDepthAndTheTightBinIsReported) {
  const BinRunSummary& shallow = Run(450, 25);
  const BinRunSummary& deep = Run(450, 50);
  ASSERT_TRUE(shallow.steady_found && deep.steady_found);
  // Passive earth pressure on a narrow tool grows faster than linearly with depth (about d^2 for
  // the gravitational term): doubling the depth must raise the draft by well over 50 %.
  EXPECT_GT(deep.draft_N, 1.5 * shallow.draft_N)
      << "25 mm: " << shallow.draft_N << " N, 50 mm: " << deep.draft_N << " N";
  ASSERT_TRUE(shallow.rupture_found && deep.rupture_found);
  EXPECT_GT(deep.rupture_mm2, shallow.rupture_mm2);
  // bin_tiny is 180 mm wide for a 50 mm deep shank: the loosened zone reaches the side walls.
  bool side = false;
  for (const auto& w : deep.warnings) side |= w.find("side wall") != std::string::npos;
  EXPECT_TRUE(side) << deep.ToString();
  EXPECT_EQ(sweep::Get(deep.Outputs(), "domain_warnings"),
            static_cast<double>(deep.warnings.size()));
}

TEST_F(SoilBinPhysicsTest, DraftRisesWithSpeed) {
  const BinRunSummary& slow = Run(150, 40);
  const BinRunSummary& fast = Run(600, 40);
  ASSERT_TRUE(slow.steady_found && fast.steady_found);
  // The inertial term (soil accelerated to the tool speed, rho v^2 A) raises the draft.
  EXPECT_GT(fast.draft_N, slow.draft_N)
      << "150 mm/s: " << slow.draft_N << " N, 600 mm/s: " << fast.draft_N << " N";
}

TEST_F(SoilBinPhysicsTest, SweepCliResumesAndWritesTheValidateTable) {
  const auto sweep_file = dir_->path() / "sweep.yaml";
  const std::string bin = testing::TestDataPath("soil_bin/bin_tiny.yaml").string();
  ASSERT_TRUE(WriteFileAtomically(sweep_file, "bin: " + bin +
                                                  "\nconditions:\n"
                                                  "  - {speed_mm_s: 450, depth_mm: 25}\n"
                                                  "  - {speed_mm_s: 450, depth_mm: 50}\n")
                  .ok());
  const std::string cmd = testing::BinaryPath("soilbin-dem").string() + " sweep " +
                          sweep_file.string() + " --output-dir " + (dir_->path() / "sw").string() +
                          " --bed-cache " + BedCache().string() + " -q";
  std::string out;
  ASSERT_EQ(testing::RunCommand(cmd, &out), 0) << out;
  auto table = ReadFileToString(dir_->path() / "sw" / "baseline.csv");
  ASSERT_TRUE(table.ok());
  EXPECT_EQ(table->substr(0, table->find('\n')),
            "speed_mm_s,depth_mm,draft_N,vertical_N,lateral_N,rupture_mm2,width_mm,height_mm,"
            "draft_window_sd_N,steady_found,rupture_found,domain_warnings,particles");
  // Rerun: both conditions reused (same table, byte for byte).
  ASSERT_EQ(testing::RunCommand(cmd, &out), 0) << out;
  auto again = ReadFileToString(dir_->path() / "sw" / "baseline.csv");
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, *table);
  auto summary = ReadFileToString(dir_->path() / "sw" / "sweep_summary.json");
  ASSERT_TRUE(summary.ok());
  EXPECT_NE(summary->find("\"reused\": 2"), std::string::npos) << *summary;
}

}  // namespace
}  // namespace soilbin::soil_bin
