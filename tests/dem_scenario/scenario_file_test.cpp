// Scenario files: schema validation with line numbers, the hash, common random numbers (the
// soilbin-dem tool end to end is tests/apps/soilbin-dem).
#include "soilbin/dem_scenario/scenario_file.h"

#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "soilbin/core/check.h"
#include "soilbin/core/file_util.h"
#include "soilbin/dem/effect.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::SampleDataPath;
using soilbin::testing::ScratchDir;

// tests/data/dem/tiny_run.yaml: 120 particles, 300 steps, a shank.
const std::string kTiny = [] {
  auto text = ReadFileToString(soilbin::testing::TestDataPath("dem/tiny_run.yaml"));
  SOILBIN_CHECK(text.ok()) << text.status().ToString();
  return *text;
}();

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

TEST(DemScenarioFileTest, EmbeddedSchemaIsTheOneInDataSchemaWithTheCatalogueFilledIn) {
  auto text =
      ReadFileToString(soilbin::testing::SourcePath("data_schema/dem_scenario.schema.json"));
  ASSERT_TRUE(text.ok());
  // The loader's schema is the file's, but for the effect names: the file says "a string", the
  // loader lists this build's catalogue in its order.
  nlohmann::ordered_json file = nlohmann::ordered_json::parse(*text);
  const nlohmann::ordered_json loader = nlohmann::ordered_json::parse(ScenarioSchemaText());
  auto& name =
      file["properties"]["pairs"]["items"]["properties"]["effects"]["items"]["properties"]["name"];
  EXPECT_FALSE(name.contains("enum")) << "the file lists effect names again";
  std::vector<std::string> catalogue;
  for (const auto& e : EffectCatalogue::Get().effects()) catalogue.push_back(e->info().name);
  ASSERT_FALSE(catalogue.empty());
  name["enum"] = catalogue;
  EXPECT_EQ(file, loader);
}

TEST(DemScenarioFileTest, EveryCatalogueEffectCanBeEnabledFromAScenarioFile) {
  // Every registered effect can be switched on from a scenario file (the loader's schema lists the
  // catalogue; before, a hand-kept list in the file could miss one).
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

TEST(DemScenarioFileTest, PrecisionIsReadAndHashedOnlyWhenNotTheDefault) {
  const Scenario a = ParseScenarioYaml(kTiny, "a.yaml").value();
  EXPECT_EQ(a.options.precision, Precision::kDouble);
  std::string text = kTiny;
  text.replace(text.find("time_step:"), 10, "precision: double\ntime_step:");
  const Scenario d = ParseScenarioYaml(text, "d.yaml").value();
  // Scenarios and checkpoints written before the option keep their hash.
  EXPECT_EQ(d.Hash(), a.Hash());
  text.replace(text.find("precision: double"), 17, "precision: mixed");
  const Scenario m = ParseScenarioYaml(text, "m.yaml").value();
  EXPECT_EQ(m.options.precision, Precision::kMixed);
  EXPECT_NE(m.Hash(), a.Hash());
  // Another value is refused by the schema's enum, with its line.
  text.replace(text.find("precision: mixed"), 16, "precision: single");
  const auto bad = ParseScenarioYaml(text, "s.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("s.yaml:4:"), std::string::npos) << bad.status().message();
}

TEST(DemScenarioFileTest, ABedOfTheCheckpointVersionBeforeStillSeedsARun) {
  // tests/data/dem/bed_v3.ckpt: 27 spheres of 3 mm written by the build before checkpoint
  // version 4 (tests/data/bad/checkpoint/scenario.yaml with output.checkpoint). Its particles
  // are read (a cached or prepared bed keeps working), a restart from it is refused by version.
  const auto bed = soilbin::testing::TestDataPath("dem/bed_v3.ckpt");
  auto ps = ReadCheckpointParticles(bed);
  ASSERT_TRUE(ps.ok()) << ps.status().ToString();
  ASSERT_EQ(ps->size(), 27u);
  for (const auto& p : *ps) {
    EXPECT_DOUBLE_EQ(p.radius, 1.5e-3);
    EXPECT_TRUE((p.position.array() > -0.005).all() && (p.position.array() < 0.045).all())
        << p.position.transpose();
  }
  auto sc = LoadScenarioFile(soilbin::testing::TestDataPath("bad/checkpoint/scenario.yaml"));
  ASSERT_TRUE(sc.ok()) << sc.status().ToString();
  auto sim = BuildSimulation(*sc);
  ASSERT_TRUE(sim.ok()) << sim.status().ToString();
  const Status s = (*sim)->LoadCheckpoint(bed, 0);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("checkpoint version 3, this build reads 4"), std::string::npos)
      << s.message();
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

}  // namespace
}  // namespace soilbin::dem
