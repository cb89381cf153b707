// soilbin-dem end to end: run (outputs, restart identity), effects, shank and exit codes.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "soilbin/core/check.h"
#include "soilbin/core/file_util.h"
#include "soilbin/dem/geometry.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::BinaryPath;
using soilbin::testing::RunCommand;
using soilbin::testing::ScratchDir;

// tests/data/dem/tiny_run.yaml: 120 particles, 300 steps, a shank.
std::string Tiny() {
  auto text = ReadFileToString(soilbin::testing::TestDataPath("dem/tiny_run.yaml"));
  SOILBIN_CHECK(text.ok()) << text.status().ToString();
  return *text;
}

TEST(SoilbinDemToolTest, RunWritesOutputsAndRestartIsBitIdentical) {
  ScratchDir dir;
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "tiny.yaml", Tiny()));
  const std::string tool = BinaryPath("soilbin-dem").string();
  std::string out;
  ASSERT_EQ(
      RunCommand(tool + " run " + (dir / "tiny.yaml").string() + " -q --threads 1 --output-dir " +
                     (dir / "full").string() + " --summary-json " + (dir / "s.json").string(),
                 &out),
      0)
      << out;
  for (const char* f : {"full/energy.csv", "full/geometry_forces.csv", "full/particles_000000.vtk",
                        "full/particles_000002.vtk", "s.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  auto vtk = ReadFileToString(dir / "full/particles_000002.vtk");
  ASSERT_TRUE(vtk.ok());
  for (const char* key : {"POINTS", "VECTORS velocity double", "VECTORS displacement double",
                          "SCALARS contact_count int 1"}) {
    EXPECT_NE(vtk->find(key), std::string::npos) << key;
  }
  // 150 steps, checkpoint, then continue to 300: the final snapshot is the same bytes.
  std::string half = Tiny();
  half.replace(half.find("steps: 300"), 10, "steps: 150");
  half.replace(half.find("output: {"), 9, "output: {checkpoint: half.ckpt, ");
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "half.yaml", half));
  ASSERT_EQ(RunCommand(tool + " run " + (dir / "half.yaml").string() + " -q --output-dir " +
                           (dir / "a").string(),
                       &out),
            0)
      << out;
  ASSERT_EQ(
      RunCommand(tool + " run " + (dir / "half.yaml").string() + " -q --steps 300 --restart " +
                     (dir / "a/half.ckpt").string() + " --output-dir " + (dir / "b").string(),
                 &out),
      0)
      << out;
  auto a = ReadFileToString(dir / "full/particles_000002.vtk");
  auto b = ReadFileToString(dir / "b/particles_000001.vtk");
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(*a, *b);
  // A checkpoint of another scenario is refused (exit 1).
  ASSERT_EQ(RunCommand(tool + " run " + (dir / "tiny.yaml").string() + " -q --restart " +
                           (dir / "a/half.ckpt").string() + " --output-dir " + (dir / "c").string(),
                       &out),
            1)
      << out;
  EXPECT_NE(out.find("scenario hash"), std::string::npos) << out;
}

TEST(SoilbinDemToolTest, EffectsShankAndExitCodes) {
  ScratchDir dir;
  const std::string tool = BinaryPath("soilbin-dem").string();
  std::string out;
  ASSERT_EQ(RunCommand(tool + " effects --json " + (dir / "e.json").string(), &out), 0);
  EXPECT_NE(out.find("eepa"), std::string::npos);
  EXPECT_NE(out.find("surface_energy"), std::string::npos);
  // Every effect names the parameter that scales it from zero (what a diagnosis varies).
  auto listed = ReadFileToString(dir / "e.json");
  ASSERT_TRUE(listed.ok());
  EXPECT_NE(listed->find("\"strength_parameter\": \"surface_tension\""), std::string::npos);
  EXPECT_NE(out.find("strength: adhesion_stress"), std::string::npos);
  ASSERT_EQ(RunCommand(tool + " shank -q --output " + (dir / "s.stl").string(), &out), 0) << out;
  auto stl = ReadStl(dir / "s.stl");
  ASSERT_TRUE(stl.ok());
  EXPECT_EQ(stl->size(), 12u);
  EXPECT_EQ(RunCommand(tool + " --help", &out), 0);
  EXPECT_EQ(RunCommand(tool + " run --no-such-flag x.yaml", &out), 2);
  EXPECT_EQ(RunCommand(tool + " frobnicate", &out), 2);
  EXPECT_EQ(RunCommand(tool + " run " + (dir / "missing.yaml").string(), &out), 1);
}

}  // namespace
}  // namespace soilbin::dem
