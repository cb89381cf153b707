// Scenario files: schema validation with line numbers, the hash, common random numbers, and the
// soilbin-dem tool end to end (outputs, restart identity, exit codes).
#include "soilbin/dem_scenario/scenario_file.h"

#include <gtest/gtest.h>

#include <cstring>

#include "soilbin/core/file_util.h"
#include "soilbin/dem/effect.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::BinaryPath;
using soilbin::testing::RunCommand;
using soilbin::testing::SampleDataPath;
using soilbin::testing::ScratchDir;

constexpr char kTiny[] = R"(name: tiny
seed: 7
steps: 300
time_step: 2.0e-5
domain: {min: [-0.01, -0.01, -0.01], max: [0.03, 0.03, 0.1]}
materials:
  - {name: soil, density: 2177, shear_modulus: 5.63e6, poisson_ratio: 0.32}
pairs:
  - materials: [soil, soil]
    restitution: 0.3
    friction: 0.5
    rolling_friction: 0.2
    effects:
      - {name: rolling_epsd}
particles:
  - lattice:
      min: [0, 0, 0]
      max: [0.02, 0.02, 0.03]
      count: 120
      material: soil
      diameter: {distribution: uniform, min: 0.0027, max: 0.0033}
geometry:
  - {name: bin, material: soil, box: {min: [0, 0, 0], max: [0.02, 0.02, 0.1]}}
  - name: blade
    material: soil
    shank: {rake_angle_deg: 45, thickness: 0.01, fore_aft_width: 0.01, length: 0.03, tip: [0.002, 0.01, 0.004]}
    motion: {profile: [[0, 0, 0, 0], [0.002, 0.2, 0, 0]]}
    carve_distance: 0.0017
output: {energy_interval: 50, force_interval: 50, vtk_interval: 150}
)";

TEST(DemScenarioFileTest, SampleScenariosAreValid) {
  for (const char* f :
       {"dem/settle_small.yaml", "dem/shank_small.yaml", "dem/soil_bin_full.yaml"}) {
    auto s = LoadScenarioFile(SampleDataPath(f));
    EXPECT_TRUE(s.ok()) << f << ": " << s.status().ToString();
  }
}

TEST(DemScenarioFileTest, SchemaErrorsNameLineColumnAndPath) {
  std::string bad = kTiny;
  bad.replace(bad.find("restitution: 0.3"), 16, "restitution: 1.5");
  auto s = ParseScenarioYaml(bad, "bad.yaml");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find(
                "bad.yaml:10:18: pairs[0].restitution: expected a number > 0, ≤ 1, found 1.5"),
            std::string::npos)
      << s.status().message();
  std::string typo = kTiny;
  typo.replace(typo.find("friction: 0.5"), 9, "frction:");
  s = ParseScenarioYaml(typo, "typo.yaml");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("unknown key 'frction'"), std::string::npos)
      << s.status().message();
  std::string effect = kTiny;
  effect.replace(effect.find("rolling_epsd}"), 13, "rolling_epsdd}");
  s = ParseScenarioYaml(effect, "e.yaml");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("expected one of rolling_"), std::string::npos)
      << s.status().message();
  EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
}

TEST(DemScenarioFileTest, EmbeddedSchemaIsTheOneInDataSchema) {
  auto text =
      ReadFileToString(soilbin::testing::SourcePath("data_schema/dem_scenario.schema.json"));
  ASSERT_TRUE(text.ok());
  EXPECT_EQ(*text, ScenarioSchemaText());
}

TEST(DemScenarioFileTest, EveryCatalogueEffectCanBeEnabledFromAScenarioFile) {
  // The schema's list of effect names must follow the catalogue: an effect that is registered but
  // missing from the schema could not be switched on from a scenario file.
  const std::string tiny = kTiny;
  const std::string key = "{name: rolling_epsd}";
  const std::size_t at = tiny.find(key);
  ASSERT_NE(at, std::string::npos);
  for (const auto& effect : EffectCatalogue::Get().effects()) {
    std::string text = tiny;
    text.replace(at, key.size(), "{name: " + effect->info().name + "}");
    auto s = ParseScenarioYaml(text, "effect.yaml");
    EXPECT_TRUE(s.ok()) << effect->info().name << ": " << s.status().ToString();
  }
}

TEST(DemScenarioFileTest, HashCoversDynamicsNotOutputs) {
  const Scenario a = ParseScenarioYaml(kTiny, "a.yaml").value();
  Scenario b = a;
  b.output.directory = "elsewhere";
  b.options.num_threads = 2;
  EXPECT_EQ(a.Hash(), b.Hash());
  b.pairs[0].properties.friction = 0.51;
  EXPECT_NE(a.Hash(), b.Hash());
}

TEST(DemScenarioFileTest, CommonRandomNumbersGiveTheSameBedWithAnotherEffect) {
  const Scenario a = ParseScenarioYaml(kTiny, "a.yaml").value();
  Scenario b = a;
  b.pairs[0].properties.effects = {{"linear_cohesion", {{"energy_density", 1e5}}}};
  auto sa = BuildSimulation(a), sb = BuildSimulation(b);
  ASSERT_TRUE(sa.ok()) << sa.status().ToString();
  ASSERT_TRUE(sb.ok());
  const auto& pa = (*sa)->particles();
  const auto& pb = (*sb)->particles();
  ASSERT_EQ(pa.size(), pb.size());
  EXPECT_LT(pa.size(), 120u) << "the blade carved some particles";
  EXPECT_EQ(std::memcmp(pa.x.data(), pb.x.data(), pa.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(pa.radius.data(), pb.radius.data(), pa.size() * sizeof(double)), 0);
  Scenario c = a;
  c.seed = 8;
  auto sc = BuildSimulation(c);
  ASSERT_TRUE(sc.ok());
  EXPECT_NE(std::memcmp(pa.radius.data(), (*sc)->particles().radius.data(), 8 * sizeof(double)), 0);
}

TEST(SoilbinDemToolTest, RunWritesOutputsAndRestartIsBitIdentical) {
  ScratchDir dir;
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "tiny.yaml", kTiny));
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
  std::string half = kTiny;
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
