// The diagnosis hand-over to `soilbin-dem sweep` without a DEM run: the conditions CSV, the
// effect override (parsing, catalogue checks, pair roles, merging into a variant), the seed in
// the bed key and the SCENARIO kind (the CLI's refusals: tests/apps/soilbin-dem).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "soilbin/core/file_util.h"
#include "soilbin/core/sha256.h"
#include "soilbin/dem/scenario.h"
#include "soilbin/dem/simulation.h"
#include "soilbin/soil_bin/effect_override.h"
#include "soilbin/soil_bin/soil_bin.h"
#include "soilbin/soil_bin/sweep_file.h"
#include "test_util.h"

namespace soilbin::soil_bin {
namespace {

namespace fs = std::filesystem;

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

BinSettings TinyBin() {
  auto s = LoadBinFile(testing::TestDataPath("soil_bin/bin_tiny.yaml"));
  SOILBIN_CHECK(s.ok()) << s.status().ToString();
  return *s;
}

const dem::Scenario::Pair& PairOf(const dem::Scenario& sc, const std::string& a,
                                  const std::string& b) {
  for (const auto& p : sc.pairs) {
    if ((p.a == a && p.b == b) || (p.a == b && p.b == a)) return p;
  }
  SOILBIN_CHECK(false) << "no pair " << a << "," << b;
  return sc.pairs.front();
}

double Given(const dem::EffectSetting& e, const std::string& name) {
  for (const auto& [k, v] : e.given) {
    if (k == name) return v;
  }
  return std::nan("");
}

// Writes `text` to dir/name and returns the path.
fs::path Write(const testing::ScratchDir& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  SOILBIN_CHECK(WriteFileAtomically(p, text).ok());
  return p;
}

TEST(SweepConditionsCsvTest, KeepsTheOrderAndIgnoresOtherColumns) {
  testing::ScratchDir dir;
  // As soilbin-diagnose writes it, with extra columns and a comment.
  const auto p = Write(dir, "c.csv",
                       "run,depth_mm,speed_mm_s,note\n# screening\n1,25,450,a\n2,40,600,b\n"
                       "3,25,600,\"x,y\"\n");
  auto c = LoadConditionsCsv(p);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  ASSERT_EQ(c->size(), 3u);
  EXPECT_EQ((*c)[0].speed_mm_s, 450);
  EXPECT_EQ((*c)[0].depth_mm, 25);
  EXPECT_EQ((*c)[1].speed_mm_s, 600);
  EXPECT_EQ((*c)[1].depth_mm, 40);
  EXPECT_EQ((*c)[2].speed_mm_s, 600);
  EXPECT_EQ((*c)[2].depth_mm, 25);
}

TEST(SweepConditionsCsvTest, ErrorsNameFileLineColumnAndWhatWasExpected) {
  testing::ScratchDir dir;
  {
    const auto p = Write(dir, "a.csv", "speed_mm_s,depth_mm\n450,25\n# c\n450,abc\n");
    auto c = LoadConditionsCsv(p);
    ASSERT_FALSE(c.ok());
    const std::string m = c.status().message();
    EXPECT_TRUE(Has(m, p.string() + ":4:2")) << m;
    EXPECT_TRUE(Has(m, "depth_mm")) << m;
    EXPECT_TRUE(Has(m, "expected a number")) << m;
  }
  {
    const auto p = Write(dir, "b.csv", "x,speed_mm_s,depth_mm\n1,-450,25\n");
    auto c = LoadConditionsCsv(p);
    ASSERT_FALSE(c.ok());
    EXPECT_TRUE(Has(c.status().message(), p.string() + ":2:2 'speed_mm_s': expected a positive"))
        << c.status().message();
  }
  {
    const auto p = Write(dir, "d.csv", "speed_mm_s,depth_mm\n450,25\n600,40\n450,25.0\n");
    auto c = LoadConditionsCsv(p);
    ASSERT_FALSE(c.ok());
    EXPECT_TRUE(Has(c.status().message(), p.string() + ":4")) << c.status().message();
    EXPECT_TRUE(Has(c.status().message(), "twice (line 2)")) << c.status().message();
  }
  {
    const auto p = Write(dir, "e.csv", "speed_mm_s,depth\n450,25\n");
    auto c = LoadConditionsCsv(p);
    ASSERT_FALSE(c.ok());
    EXPECT_TRUE(Has(c.status().message(), "no column 'depth_mm'")) << c.status().message();
  }
  {
    const auto p = Write(dir, "f.csv", "speed_mm_s,depth_mm\n");
    EXPECT_FALSE(LoadConditionsCsv(p).ok());
  }
  {
    const auto p = Write(dir, "g.csv", "speed_mm_s,depth_mm\n450,25,1\n");
    EXPECT_FALSE(LoadConditionsCsv(p).ok());
  }
}

TEST(EffectOverrideTest, ParsesTheDiagnosisFormatAndIgnoresItsBookkeeping) {
  const std::string text =
      "{\"format\": \"soilbin-effect-override/1\", \"status\": \"some-future-status\",\n"
      " \"baseline_scenario\": \"x.yaml\", \"effects\": [{\"name\": \"adh\", "
      "\"effect\": \"tool_adhesion\", \"pair\": \"particle-tool\", \"parameter\": "
      "\"adhesion_stress\", \"unit\": \"Pa\", \"value\": 5000, \"value_ci95\": [null, 1], "
      "\"theta\": 0.5}], \"indistinguishable_alternatives\": []}\n";
  auto o = ParseEffectOverride(text, "o.json");
  ASSERT_TRUE(o.ok()) << o.status().ToString();
  EXPECT_EQ(o->sha256, Sha256Hex(text));
  EXPECT_EQ(o->status, "some-future-status");
  ASSERT_EQ(o->effects.size(), 1u);
  EXPECT_EQ(o->effects[0].effect, "tool_adhesion");
  EXPECT_EQ(o->effects[0].pair, "particle-tool");
  EXPECT_EQ(o->effects[0].parameter, "adhesion_stress");
  EXPECT_EQ(o->effects[0].value, 5000);
  auto empty =
      ParseEffectOverride("{\"format\": \"soilbin-effect-override/1\", \"effects\": []}", "b");
  ASSERT_TRUE(empty.ok()) << empty.status().ToString();
  EXPECT_TRUE(empty->effects.empty());
}

TEST(EffectOverrideTest, RefusesBadFieldsUnknownEffectsParametersAndOutOfRangeValues) {
  auto error = [](const std::string& effects,
                  const std::string& format = "\"soilbin-effect-override/1\"") {
    auto o =
        ParseEffectOverride("{\"format\": " + format + ", \"effects\": " + effects + "}", "o.json");
    return o.ok() ? std::string("ok") : o.status().message();
  };
  const std::string adh =
      "\"effect\": \"tool_adhesion\", \"pair\": \"particle-tool\", \"parameter\": "
      "\"adhesion_stress\"";
  EXPECT_EQ(error("[{" + adh + ", \"value\": 1}]"), "ok");
  std::string m = error("[]", "\"soilbin-effect-override/2\"");
  EXPECT_TRUE(Has(m, "o.json: format: expected \"soilbin-effect-override/1\"")) << m;
  m = error("{}");
  EXPECT_TRUE(Has(m, "o.json: effects: expected an array")) << m;
  m = error("[{" + adh + ", \"value\": 1}, {" + adh + ", \"value\": \"abc\"}]");
  EXPECT_TRUE(Has(m, "o.json: effects[1].value: expected a number, found \"abc\"")) << m;
  m = error("[{\"pair\": \"particle-tool\", \"parameter\": \"x\", \"value\": 1}]");
  EXPECT_TRUE(Has(m, "effects[0].effect: missing")) << m;
  m = error(
      "[{\"effect\": \"glue\", \"pair\": \"particle-tool\", \"parameter\": \"x\", "
      "\"value\": 1}]");
  EXPECT_TRUE(Has(m, "effects[0].effect: unknown effect 'glue'")) << m;
  EXPECT_TRUE(Has(m, "tool_adhesion")) << m;  // The catalogue is listed.
  m = error(
      "[{\"effect\": \"tool_adhesion\", \"pair\": \"particle-tool\", \"parameter\": "
      "\"stress\", \"value\": 1}]");
  EXPECT_TRUE(Has(m, "effects[0].parameter: effect 'tool_adhesion' has no parameter 'stress'"))
      << m;
  EXPECT_TRUE(Has(m, "adhesion_stress")) << m;
  // The catalogue's range of adhesion_stress is [0, 1e8] Pa.
  m = error("[{" + adh + ", \"value\": -5}]");
  EXPECT_TRUE(Has(m,
                  "effects[0].value: tool_adhesion.adhesion_stress = -5 Pa is outside its "
                  "valid range [0, 1e+08]"))
      << m;
  m = error("[{" + adh + ", \"value\": 2e8}]");
  EXPECT_TRUE(Has(m, "outside its valid range")) << m;
  m = error("[{" + adh + ", \"value\": 1}, {" + adh + ", \"value\": 2}]");
  EXPECT_TRUE(Has(m,
                  "effects[1]: sets tool_adhesion.adhesion_stress at pair 'particle-tool' "
                  "again"))
      << m;
  // A syntax error gives the line and column.
  auto bad = ParseEffectOverride("{\"format\": \"soilbin-effect-override/1\",\n \"effects\": [,]}",
                                 "s.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_TRUE(Has(bad.status().message(), "s.json:2:")) << bad.status().message();
}

TEST(EffectOverrideTest, PairRolesAndMaterialNames) {
  const BinSettings s = TinyBin();  // soil and steel.
  using P = std::pair<std::string, std::string>;
  auto pair = [&](const std::string& name) {
    auto r = ResolveOverridePair(name, s);
    return r.ok() ? *r : P{"error", r.status().message()};
  };
  EXPECT_EQ(pair("particle-particle"), (P{"soil", "soil"}));
  EXPECT_EQ(pair("particle-tool"), (P{"soil", "steel"}));
  EXPECT_EQ(pair("particle-geometry"), (P{"soil", "steel"}));
  EXPECT_EQ(pair("soil-steel"), (P{"soil", "steel"}));
  EXPECT_EQ(pair("steel, soil"), (P{"steel", "soil"}));
  EXPECT_EQ(pair("steel-steel"), (P{"steel", "steel"}));
  const P unknown = pair("soil-glass");
  EXPECT_EQ(unknown.first, "error");
  EXPECT_TRUE(Has(unknown.second, "unknown pair 'soil-glass'")) << unknown.second;
  EXPECT_TRUE(Has(unknown.second, "soil, steel")) << unknown.second;  // The materials listed.
  // Material names with '-' in them: every cut is tried, two readings are ambiguous.
  BinSettings t = s;
  t.physics.materials.clear();
  for (const char* n : {"a", "a-b", "b-c", "c", "wet-soil"}) {
    dem::Material m;
    m.name = n;
    t.physics.materials.push_back(m);
  }
  auto one = ResolveOverridePair("wet-soil-c", t);
  ASSERT_TRUE(one.ok()) << one.status().ToString();
  EXPECT_EQ(*one, (P{"wet-soil", "c"}));
  auto two = ResolveOverridePair("a-b-c", t);
  ASSERT_FALSE(two.ok());
  EXPECT_TRUE(Has(two.status().message(), "ambiguous")) << two.status().message();
}

EffectOverride Override(const std::vector<EffectOverrideEntry>& e) {
  EffectOverride o;
  o.source = "o.json";
  o.effects = e;
  return o;
}

TEST(EffectOverrideTest, SwitchesTheEffectOnAtItsPairWithTheOtherParametersAtDefaults) {
  const BinSettings s = TinyBin();
  Variant v;
  SOILBIN_ASSERT_OK(ApplyEffectOverride(
      Override({{"tool_adhesion", "particle-tool", "adhesion_stress", 5000}}), s, &v));
  dem::Scenario m = s.physics;
  SOILBIN_ASSERT_OK(ApplyVariant(v, &m));
  const auto& st = PairOf(m, "soil", "steel").properties.effects;
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0].name, "tool_adhesion");
  ASSERT_EQ(st[0].given.size(), 1u);  // geometry_only stays at its default.
  EXPECT_EQ(Given(st[0], "adhesion_stress"), 5000);
  // The other pairs are untouched.
  EXPECT_EQ(PairOf(m, "soil", "soil").properties.effects.size(),
            PairOf(s.physics, "soil", "soil").properties.effects.size());
  EXPECT_TRUE(PairOf(m, "steel", "steel").properties.effects.empty());
  SOILBIN_EXPECT_OK(CheckVariantBuilds(s, v));
}

TEST(EffectOverrideTest, AnEffectAlreadyOnThePairChangesOnlyThatParameter) {
  const BinSettings s = TinyBin();
  // The model has rolling_epsd on [soil, soil] (no parameters given): the override sets its
  // coefficient without adding a second rolling_epsd.
  {
    Variant v;
    SOILBIN_ASSERT_OK(ApplyEffectOverride(
        Override({{"rolling_epsd", "particle-particle", "coefficient", 0.3}}), s, &v));
    dem::Scenario m = s.physics;
    SOILBIN_ASSERT_OK(ApplyVariant(v, &m));
    const auto& ss = PairOf(m, "soil", "soil").properties.effects;
    ASSERT_EQ(ss.size(), PairOf(s.physics, "soil", "soil").properties.effects.size());
    int n = 0;
    for (const auto& e : ss) {
      if (e.name == "rolling_epsd") {
        ++n;
        EXPECT_EQ(Given(e, "coefficient"), 0.3);
      }
    }
    EXPECT_EQ(n, 1);
  }
  // A variant that sets tool_adhesion with both parameters: the override changes one of them;
  // two entries on one effect merge.
  Variant v;
  v.name = "sticky";
  PairOverride po;
  po.a = "steel";
  po.b = "soil";
  po.effects = {{"tool_adhesion", {{"adhesion_stress", 100.0}, {"geometry_only", 0.0}}}};
  v.pairs = {po};
  SOILBIN_ASSERT_OK(
      ApplyEffectOverride(Override({{"tool_adhesion", "soil-steel", "adhesion_stress", 7000},
                                    {"linear_cohesion", "particle-tool", "energy_density", 1000}}),
                          s, &v));
  dem::Scenario m = s.physics;
  SOILBIN_ASSERT_OK(ApplyVariant(v, &m));
  const auto& st = PairOf(m, "soil", "steel").properties.effects;
  ASSERT_EQ(st.size(), 2u);
  EXPECT_EQ(st[0].name, "tool_adhesion");
  EXPECT_EQ(Given(st[0], "adhesion_stress"), 7000);
  EXPECT_EQ(Given(st[0], "geometry_only"), 0.0);
  EXPECT_EQ(st[1].name, "linear_cohesion");
  EXPECT_EQ(Given(st[1], "energy_density"), 1000);
}

TEST(EffectOverrideTest, RefusesPairsTheModelLacksAndModelsTheEngineCannotBuild) {
  BinSettings s = TinyBin();
  std::erase_if(s.physics.pairs, [](const auto& p) { return p.a == "steel" && p.b == "steel"; });
  Variant v;
  const Status st = ApplyEffectOverride(
      Override({{"tool_adhesion", "steel-steel", "adhesion_stress", 1}}), s, &v);
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(Has(st.message(), "o.json: effects[0].pair: the model")) << st.message();
  EXPECT_TRUE(Has(st.message(), "no contact pair [steel, steel]")) << st.message();
  EXPECT_TRUE(v.pairs.empty());
  Variant w;
  const Status pair = ApplyEffectOverride(
      Override({{"tool_adhesion", "particle-glass", "adhesion_stress", 1}}), s, &w);
  ASSERT_FALSE(pair.ok());
  EXPECT_TRUE(Has(pair.message(), "o.json: effects[0].pair: unknown pair")) << pair.message();
  // Two normal laws on one pair: each entry is valid, the engine refuses the combination, and
  // CheckVariantBuilds says so before any bed is prepared.
  const BinSettings full = TinyBin();
  Variant one;
  SOILBIN_ASSERT_OK(ApplyEffectOverride(
      Override({{"hysteretic_spring", "particle-particle", "plasticity_ratio", 0.3}}), full, &one));
  SOILBIN_EXPECT_OK(CheckVariantBuilds(full, one));
  Variant laws;
  SOILBIN_ASSERT_OK(ApplyEffectOverride(
      Override({{"eepa", "particle-particle", "surface_energy", 1},
                {"hysteretic_spring", "particle-particle", "plasticity_ratio", 0.3}}),
      full, &laws));
  const Status build = CheckVariantBuilds(full, laws);
  ASSERT_FALSE(build.ok());
  EXPECT_TRUE(Has(build.message(), "variant 'baseline': the model does not build"))
      << build.message();
}

TEST(EffectOverrideTest, NoEffectsKeepTheFingerprintAndAnEffectChangesIt) {
  const BinSettings s = TinyBin();
  BedSummary bed;
  bed.bed_hash = BedHash(s);
  const Variant base;
  Variant none = base;
  SOILBIN_ASSERT_OK(ApplyEffectOverride(Override({}), s, &none));
  EXPECT_EQ(none.CanonicalText(), base.CanonicalText());
  EXPECT_EQ(SweepFingerprint(s, bed, none), SweepFingerprint(s, bed, base));
  Variant adh = base;
  SOILBIN_ASSERT_OK(ApplyEffectOverride(
      Override({{"tool_adhesion", "particle-tool", "adhesion_stress", 5000}}), s, &adh));
  EXPECT_NE(SweepFingerprint(s, bed, adh), SweepFingerprint(s, bed, base));
  Variant adh2 = base;
  SOILBIN_ASSERT_OK(ApplyEffectOverride(
      Override({{"tool_adhesion", "particle-tool", "adhesion_stress", 5001}}), s, &adh2));
  EXPECT_NE(SweepFingerprint(s, bed, adh2), SweepFingerprint(s, bed, adh));
  // The bed is prepared with the unmodified model: the override does not change it.
  EXPECT_EQ(BedHash(s), bed.bed_hash);
}

TEST(SweepSeedTest, TheSeedKeysTheBedAndChangesThePacking) {
  BinSettings a = TinyBin();
  BinSettings b = a;
  b.physics.seed = a.physics.seed + 1;
  BinSettings a2 = a;
  EXPECT_EQ(BedHash(a), BedHash(a2));
  EXPECT_NE(BedHash(a), BedHash(b));
  BedSummary bed;
  bed.bed_hash = BedHash(a);
  EXPECT_NE(SweepFingerprint(a, bed, Variant{}), SweepFingerprint(b, bed, Variant{}));
  // The fill itself differs (sizes and jittered positions come from the seed); the same seed
  // gives the same fill, byte for byte.
  auto fill = [](const BinSettings& s) {
    auto sim = dem::BuildSimulation(BedScenario(s));
    SOILBIN_CHECK(sim.ok()) << sim.status().ToString();
    return (*sim)->particles();
  };
  const auto pa = fill(a), pa2 = fill(a2), pb = fill(b);
  ASSERT_EQ(pa.size(), pb.size());
  ASSERT_GT(pa.size(), 1000u);
  std::size_t same_a = 0, same_b = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    same_a += pa.x[i] == pa2.x[i] && pa.radius[i] == pa2.radius[i];
    same_b += pa.x[i] == pb.x[i] && pa.radius[i] == pb.radius[i];
  }
  EXPECT_EQ(same_a, pa.size());
  EXPECT_LT(same_b, pa.size() / 100);
}

TEST(SweepScenarioTest, TellsSweepFilesFromBinFiles) {
  testing::ScratchDir dir;
  const fs::path bin = testing::TestDataPath("soil_bin/bin_tiny.yaml");
  auto k = DetectScenarioKind(bin);
  ASSERT_TRUE(k.ok()) << k.status().ToString();
  EXPECT_EQ(*k, ScenarioKind::kBinFile);
  const auto sweep = Write(dir, "s.yaml",
                           "bin: " + bin.string() +
                               "\nconditions: [{speed_mm_s: 450, depth_mm: "
                               "25}]\n");
  k = DetectScenarioKind(sweep);
  ASSERT_TRUE(k.ok()) << k.status().ToString();
  EXPECT_EQ(*k, ScenarioKind::kSweepFile);
  auto seq = DetectScenarioKind(Write(dir, "q.yaml", "name: x\nbin:\n  - 1\n  - 2\n"));
  ASSERT_FALSE(seq.ok());
  EXPECT_TRUE(Has(seq.status().message(), "q.yaml:3:3: 'bin' is neither a path nor a mapping"))
      << seq.status().message();
  auto none = DetectScenarioKind(Write(dir, "n.yaml", "name: x\n"));
  ASSERT_FALSE(none.ok());
  EXPECT_TRUE(Has(none.status().message(), "no key 'bin'")) << none.status().message();
  EXPECT_TRUE(Has(none.status().message(), "sweep file")) << none.status().message();
  EXPECT_FALSE(DetectScenarioKind(Write(dir, "l.yaml", "- a\n- b\n")).ok());

  // A bin file is one variant "baseline" whose conditions come from --conditions.
  auto need = LoadSweepScenario(bin, /*require_conditions=*/true);
  ASSERT_FALSE(need.ok());
  EXPECT_TRUE(Has(need.status().message(), "--conditions")) << need.status().message();
  auto f = LoadSweepScenario(bin, /*require_conditions=*/false);
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  EXPECT_EQ(f->kind, ScenarioKind::kBinFile);
  EXPECT_EQ(f->name, "bin_tiny");
  EXPECT_EQ(f->bin_file, bin);
  ASSERT_EQ(f->variants.size(), 1u);
  EXPECT_EQ(f->variants[0].name, "baseline");
  EXPECT_TRUE(f->conditions.empty());
  EXPECT_EQ(f->threads_per_run, 1);  // bin_tiny's `threads`.
  auto g = LoadSweepScenario(sweep);
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_EQ(g->kind, ScenarioKind::kSweepFile);
  EXPECT_EQ(g->conditions.size(), 1u);
}

}  // namespace
}  // namespace soilbin::soil_bin
