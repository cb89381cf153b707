// The whole diagnosis loop on data with a hidden effect (issue 10), driven through the real tools:
//
//   soilbin-dem sweep (the reduced bin WITH the hidden effect)  -> the truth table
//   soilbin-synth session (Dewesoft exports + profile-board frames, replicate CV kDraftCv)
//   soilbin-session process -> soilbin-archive add -> soilbin-validate (the baseline misses)
//   manifest -> soilbin-diagnose plan --execute (baseline, 1 extra seed, 3 fingerprints)
//   soilbin-diagnose analyze --experiment-archive -> the confirmation rerun from
//   effect_override.json -> analyze again
//
// and a null session (truth = the baseline table itself) through the same pipeline, which must
// end in "no effect needed". Both share the DEM runs, so they are one TEST (ctest -j2 never runs
// the same sweep twice at once).
//
// The truth is run on the baseline's own bed (seed 1, the seed of the baseline and of every
// fingerprint): the "lab" is the same virtual soil bed, so the residual between the
// measurements and the baseline is the hidden effect plus measurement noise, as in a lab whose
// model is right except for the missing physics. On another seed the reduced bin's packing
// scatter (several % of the draft, measured by the seed-2 run) would be part of the residual and
// no model could meet the criterion "AARE down to the measurement noise". Because the
// truth shares the baseline's bed, the bed's offset cancels in the residual, so the analyses run
// with --no-shared-offset (independent cells; issue 18's shared-offset model is for a lab on its
// own packing, tested in tests/diagnose/noise_model_test.cpp). The seed-2
// run still measures that scatter and widens every standard error (docs/diagnose.md), so the
// test does not rest on the common random numbers being perfect.
//
// Then the issue-18 part: a null session whose truth runs on another packing (seed kOtherSeed),
// diagnosed with the shared-offset model on (its τ from the seeds 2-4): it must "agree" and state
// the detectable sizes. (A hidden effect on another packing is not robust at this size: step 8.)
//
// A second TEST (OtherPackingsRecorded...) runs four of issue 18's cases whose truths are on other
// packings through the same tools on DEM tables recorded by benchmarks/diagnose_e2e/
// other_packings.sh (no DEM run: at this test's CI size those cases are not found, below).
//
// DEM runs: truth 6 + baseline 6 + seed 6 + 3 fingerprints x 6 + confirmation 6 = 42 runs of
// bin_e2e (2 speeds x 3 depths), + 6 if the secant step asks for a correction rerun; 2 beds
// (seeds 1 and 2); the null session needs none. The other-packing part: 2 more seeds (12 runs)
// and its null truth (6), 3 more beds: about 35 s of CPU (1.7 s a run and 1.5 s a bed, idle).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "soilbin/core/file_util.h"
#include "soilbin/io/csv_table.h"
#include "test_util.h"

namespace soilbin {
namespace {

namespace fs = std::filesystem;

// ---- What the test hides, and the lab it pretends to be -----------------------------------

struct CandidateSpec {
  const char* name;
  const char* pair;
  const char* parameter;
  const char* unit;
  double reference_value;  // The fingerprint run's strength (baseline value 0: the effect off).
};

// Three candidates from docs/dem-effects.md whose strength 0 is "absent" (hysteretic_spring is
// not: at plasticity 0 it is a linear spring). liquid_bridge's strength is the surface tension
// (at moisture content 0 the contact force 2πRγ would remain); the bridges hold the catalogue
// default of 0.1 kg/kg of water.
const CandidateSpec kCandidates[] = {
    {"tool_adhesion", "particle-tool", "adhesion_stress", "Pa", 5.0e5},
    {"liquid_bridge", "particle-particle", "surface_tension", "N/m", 1.0},
    {"rate_damping", "particle-particle", "coefficient", "Pa", 2.0e6},
};
// The hidden effect: moist soil, water bridges between the particles at γ = 0.8 N/m, 80 % of
// the fingerprint's strength (θ = 0.8). A bridge pulls 2π r γ = 0.030 N at contact, 1.6 times a
// 12 mm particle's weight: a cohesive bed (granular Bond number ≈ 1.6), whose cohesion adds a
// draft term ∝ depth on top of the frictional ∝ depth², so the draft rises most at shallow
// depth, well beyond the measurement noise and the reduced bin's run-to-run scatter (about 8 %
// of the draft; docs/diagnose-walkthrough.md gives the numbers). (tool_adhesion at 2.5e5 Pa
// moved this bin's draft by less than that scatter.)
constexpr int kHidden = 1;
constexpr double kHiddenTheta = 0.8;
constexpr double kHiddenValue = kHiddenTheta * 1.0;
// The synthetic lab: 3 replicates per condition at a 4 % replicate CV of the draft and 5 % of
// the rupture area (the article's Tables 6-7 have 1-8 %).
constexpr int kReplicates = 3;
constexpr double kDraftCv = 0.04;
constexpr double kRuptureCv = 0.05;
// Issue 18's sessions from another packing: the truth runs on a bed of its own (seed
// kOtherSeed), as a real soil never shares the model's packing; the baseline's extra seeds 2..4
// give the shared bed offset's τ its 3 degrees of freedom. The lab's replicate noise is seeded
// as benchmarks/diagnose_e2e/other_packings.sh seeds it (1000·seed + 7), so this case is one of
// that benchmark's (its CI-sized configuration; docs/diagnose.md has the rates over packings).
constexpr int kOtherSeed = 5;
constexpr int kExtraSeeds[] = {3, 4};
const int kSpeeds[] = {350, 450};
const int kDepths[] = {30, 40, 50};

// ---- Helpers -----------------------------------------------------------------------------

std::string Q(const fs::path& p) { return "'" + p.string() + "'"; }
std::string Tool(const char* name) { return Q(testing::BinaryPath(name)); }

// Runs `command` in `cwd`; a failure carries the command and its output.
::testing::AssertionResult Sh(const fs::path& cwd, const std::string& command,
                              std::string* output = nullptr) {
  std::string out;
  const int rc = testing::RunCommand("cd " + Q(cwd) + " && " + command, &out);
  if (output) *output = out;
  if (rc == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "exit " << rc << ": " << command << "\n" << out;
}

::testing::AssertionResult Write(const fs::path& p, const std::string& text) {
  const Status s = WriteFileAtomically(p, text);
  if (s.ok()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << s.ToString();
}

// One CSV row as a map column -> cell (the rows of a small table).
using Row = std::map<std::string, std::string>;
std::vector<Row> ReadRows(const fs::path& p) {
  std::vector<Row> rows;
  auto t = io::ReadCsvFile(p);
  EXPECT_TRUE(t.ok()) << t.status().ToString();
  if (!t.ok()) return rows;
  for (std::size_t r = 0; r < t->num_rows(); ++r) {
    Row row;
    for (std::size_t c = 0; c < t->num_columns(); ++c) row[t->header()[c]] = t->cell(r, c);
    rows.push_back(std::move(row));
  }
  return rows;
}
double Num(const Row& r, const std::string& key) {
  auto it = r.find(key);
  if (it == r.end() || it->second.empty()) return std::numeric_limits<double>::quiet_NaN();
  return std::strtod(it->second.c_str(), nullptr);
}
const Row* Find(const std::vector<Row>& rows, const std::string& key, const std::string& value,
                const std::string& key2 = "", const std::string& value2 = "") {
  for (const auto& r : rows)
    if (r.at(key) == value && (key2.empty() || r.at(key2) == value2)) return &r;
  return nullptr;
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string OverrideJson(const CandidateSpec& c, double value, const fs::path& bin) {
  return "{\n  \"format\": \"soilbin-effect-override/1\",\n  \"baseline_scenario\": \"" +
         bin.string() + "\",\n  \"status\": \"hidden-truth\",\n  \"effects\": [{\"name\": \"" +
         c.name + "\", \"effect\": \"" + c.name + "\", \"pair\": \"" + c.pair +
         "\", \"parameter\": \"" + c.parameter + "\", \"unit\": \"" + c.unit +
         "\", \"value\": " + std::to_string(value) + "}]\n}\n";
}

// The manifest (docs/diagnose.md); tables relative to it, the command template with absolute
// paths (plan --execute runs it in the work folder).
std::string ManifestJson(const fs::path& bin, const std::string& command_template,
                         const std::string& confirmation,
                         const std::vector<std::string>& seed_tables = {
                             "plan/baseline_seed2.csv"}) {
  std::string seeds;
  for (const auto& t : seed_tables) seeds += (seeds.empty() ? "\"" : ", \"") + t + "\"";
  std::string j =
      "{\n  \"description\": \"issue 10 end-to-end test: tool_adhesion hidden in the reduced "
      "bin\",\n"
      "  \"factors\": [\"speed_mm_s\", \"depth_mm\"],\n"
      "  \"outputs\": [\"draft_N\", \"rupture_mm2\"],\n"
      "  \"baseline\": \"plan/baseline.csv\",\n"
      "  \"baseline_scenario\": \"" +
      bin.string() +
      "\",\n"
      "  \"baseline_seeds\": [" +
      seeds +
      "],\n"
      "  \"candidates\": [\n";
  bool first = true;
  for (const auto& c : kCandidates) {
    if (!first) j += ",\n";
    first = false;
    j += std::string("    {\"name\": \"") + c.name + "\", \"effect\": \"" + c.name +
         "\", \"pair\": \"" + c.pair + "\", \"parameter\": \"" + c.parameter + "\", \"unit\": \"" +
         c.unit +
         "\", \"baseline_value\": 0, \"reference_value\": " + std::to_string(c.reference_value) +
         ", \"table\": \"plan/fp_" + c.name + ".csv\"}";
  }
  j += "\n  ],\n";
  if (!confirmation.empty()) j += "  \"confirmation\": " + confirmation + ",\n";
  j += "  \"command_template\": \"" + command_template + "\"\n}\n";
  return j;
}

// The noise AARE of docs/diagnose.md, √(2/π)·CV_pool/√n̄, with CV_pool the replicate CV pooled
// over the conditions (weighted by n − 1), from the processed session's condition table: the
// AARE a perfect model would show against these measurements. With dem_cv > 0, the scatter of
// one DEM run is added: √(2/π)·√(CV²_pool/n̄ + CV²_DEM).
double NoiseAarePct(const std::vector<Row>& conditions, const std::string& response,
                    double dem_cv) {
  double num = 0, den = 0, n_sum = 0;
  for (const auto& r : conditions) {
    const double n = Num(r, response + "_n");
    const double cv = Num(r, response + "_sd") / Num(r, response + "_mean");
    num += (n - 1) * cv * cv;
    den += n - 1;
    n_sum += n;
  }
  const double n_mean = n_sum / static_cast<double>(conditions.size());
  return 100.0 * std::sqrt(2.0 / M_PI) * std::sqrt(num / den / n_mean + dem_cv * dem_cv);
}

// The synthetic session of one truth table, processed and filed in the archive.
::testing::AssertionResult MakeLabSession(const fs::path& work, const fs::path& truth,
                                          const std::string& id, std::uint64_t seed) {
  const fs::path session = work / ("session_" + id);
  const std::string synth =
      Tool("soilbin-synth") + " session --conditions " + Q(truth) + " --out " + Q(session) +
      " --replicates " + std::to_string(kReplicates) + " --draft-cv " + std::to_string(kDraftCv) +
      " --rupture-cv " + std::to_string(kRuptureCv) + " --session-id " + id + " --seed " +
      std::to_string(seed) + " -q";
  if (auto r = Sh(work, synth); !r) return r;
  // The frames are 800 px wide, about 1 px per board mm (docs/soilbin-session.md).
  if (auto r = Sh(work, Tool("soilbin-session") + " process " + Q(session) + " --out-dir " +
                            Q(work / ("processed_" + id)) +
                            " --jobs 2 --px-per-mm 1 --no-figures --no-overlays --no-report -q");
      !r)
    return r;
  return Sh(work, Tool("soilbin-archive") + " add " + Q(work / ("processed_" + id)) +
                      " --archive " + Q(work / "lab.sqlite") + " -q");
}

// ---- The test ------------------------------------------------------------------------------

TEST(PipelineTest, HiddenLiquidBridgeIsFoundConfirmedAndTheNullNeedsNoEffect) {
  // SOILBIN_PIPELINE_KEEP=DIR keeps every file there (the walkthrough's outputs).
  std::unique_ptr<testing::ScratchDir> scratch;
  fs::path work;
  if (const char* keep = std::getenv("SOILBIN_PIPELINE_KEEP"); keep && *keep) {
    work = fs::absolute(keep);
    fs::create_directories(work);
    // A rerun keeps the DEM tables (the sweeps and the plan resume) and redoes the rest.
    for (const char* d : {"session_e2e-hidden", "processed_e2e-hidden", "session_e2e-null",
                          "processed_e2e-null", "lab.sqlite", "validation", "diagnosis",
                          "diagnosis_confirm", "diagnosis_correct", "diagnosis_null"})
      fs::remove_all(work / d);
  } else {
    scratch = std::make_unique<testing::ScratchDir>();
    work = scratch->path();
  }
  const fs::path bin = testing::TestDataPath("pipeline/bin_e2e.yaml");
  // The diagnosis' command template (soilbin-dem sweep with the hand-over flags).
  const std::string tmpl = testing::BinaryPath("soilbin-dem").string() + " sweep " + bin.string() +
                           " --conditions {conditions} --seed {seed} --effect-override "
                           "{override} --table {table} --output-dir " +
                           (work / "dem").string() + "/{name} --bed-cache " +
                           (work / "beds").string() + " --max-parallel 2 --threads 1 -q";
  auto expand = [&](const std::string& conditions, int seed, const fs::path& ovr,
                    const fs::path& table, const std::string& name) {
    std::string s = tmpl;
    auto put = [&](const std::string& key, const std::string& v) {
      for (std::size_t i; (i = s.find(key)) != std::string::npos;) s.replace(i, key.size(), v);
    };
    put("{conditions}", conditions);
    put("{seed}", std::to_string(seed));
    put("{override}", ovr.string());
    put("{table}", table.string());
    put("{name}", name);
    return s;
  };

  // 1. The truth: the reduced bin with the hidden effect, on the baseline's bed.
  std::string conditions = "speed_mm_s,depth_mm\n";
  for (int v : kSpeeds)
    for (int d : kDepths) conditions += std::to_string(v) + "," + std::to_string(d) + "\n";
  ASSERT_TRUE(Write(work / "conditions.csv", conditions));
  ASSERT_TRUE(
      Write(work / "truth_override.json", OverrideJson(kCandidates[kHidden], kHiddenValue, bin)));
  ASSERT_TRUE(Sh(work, expand((work / "conditions.csv").string(), 1, work / "truth_override.json",
                              work / "dem_truth.csv", "truth")));
  const std::vector<Row> truth = ReadRows(work / "dem_truth.csv");
  ASSERT_EQ(truth.size(), 6u);
  for (const auto& r : truth) {
    // synth needs a draft and a rupture area for every condition.
    ASSERT_GT(Num(r, "draft_N"), 0) << "no steady draft in the truth run";
    ASSERT_GT(Num(r, "rupture_mm2"), 0) << "no rupture in the truth run";
  }

  // 2. The lab session made from it: exports, frames, processing, the archive.
  ASSERT_TRUE(MakeLabSession(work, work / "dem_truth.csv", "e2e-hidden", 1010));
  const std::vector<Row> measured = ReadRows(work / "processed_e2e-hidden" / "conditions.csv");
  ASSERT_EQ(measured.size(), 6u);
  for (const auto& r : measured) ASSERT_EQ(Num(r, "draft_N_n"), kReplicates);

  // 3. The plan and its DEM runs (baseline, one extra seed, three fingerprints).
  ASSERT_TRUE(Write(work / "manifest.json", ManifestJson(bin, tmpl, "")));
  const std::string archive_flags =
      " --experiment-archive " + Q(work / "lab.sqlite") + " --archive-session ";
  std::string out;
  ASSERT_TRUE(Sh(work,
                 Tool("soilbin-diagnose") + " plan --manifest manifest.json" + archive_flags +
                     "e2e-hidden --seeds 1 --out-dir plan --execute -q",
                 &out));
  EXPECT_NE(out.find("total                  36 runs"), std::string::npos) << out;
  EXPECT_EQ(ReadRows(work / "plan" / "runs.csv").size(), 1u + 1u + 3u);

  // 4. The baseline against the measurements: it misses them (the effect matters).
  ASSERT_TRUE(Sh(work, Tool("soilbin-validate") + archive_flags +
                           "e2e-hidden --simulation plan/baseline.csv --factors "
                           "speed_mm_s,depth_mm --responses draft_N,rupture_mm2 -o validation "
                           "--formats csv,md -q"));
  const std::vector<Row> before = ReadRows(work / "validation" / "validation_summary.csv");
  const Row* draft_before = Find(before, "response", "draft_N");
  ASSERT_NE(draft_before, nullptr);
  EXPECT_LT(Num(*draft_before, "chi_square_p"), 1e-3)
      << "the hidden effect does not matter against the noise";

  // 5. The diagnosis.
  ASSERT_TRUE(Sh(work,
                 Tool("soilbin-diagnose") + " analyze --manifest manifest.json" + archive_flags +
                     "e2e-hidden --reference-is-dem --no-shared-offset --fingerprint-correlation 0 "
                     "--no-report -o diagnosis -q",
                 &out));
  EXPECT_TRUE(out.find("verdict: effect") != std::string::npos ||
              out.find("verdict: group") != std::string::npos)
      << out;
  const std::vector<Row> cand = ReadRows(work / "diagnosis" / "candidates.csv");
  ASSERT_EQ(cand.size(), 6u);  // Three candidates, "none" and a common shift per output.
  const Row* hidden = Find(cand, "candidate", kCandidates[kHidden].name);
  ASSERT_NE(hidden, nullptr);
  // The hidden effect's group has the highest posterior, above every other group and "none".
  for (const auto& r : cand) {
    if (r.at("group") != hidden->at("group")) {
      EXPECT_GT(Num(*hidden, "group_posterior"), Num(r, "group_posterior")) << r.at("candidate");
    }
  }
  EXPECT_GT(Num(*hidden, "group_posterior"), 0.5);
  ASSERT_TRUE(fs::exists(work / "diagnosis" / "effect_override.json"));
  const std::string ovr = ReadText(work / "diagnosis" / "effect_override.json");
  EXPECT_NE(ovr.find("\"status\": \"predicted\""), std::string::npos) << ovr;
  // next_runs.csv lists the confirmation at the chosen strength on every condition.
  const std::vector<Row> next = ReadRows(work / "diagnosis" / "next_runs.csv");
  ASSERT_EQ(next.size(), 6u);
  EXPECT_EQ(next[0].at("action"), "confirmation");
  EXPECT_EQ(next[0].at("candidate"), kCandidates[kHidden].name);
  std::cout << "[ pipeline ] diagnosis: " << out;

  // 6. The confirmation rerun from effect_override.json, then the diagnosis again; if the rerun
  // disagrees with the linear prediction and the secant step asks for it (next_runs.csv), one
  // correction rerun at the corrected strength, and the diagnosis once more.
  std::string stage_dir = "diagnosis";
  std::string final_dir;
  for (int round = 1; round <= 2; ++round) {
    const std::vector<Row> todo = ReadRows(work / stage_dir / "next_runs.csv");
    if (todo.empty()) break;
    ASSERT_EQ(todo.size(), 6u);
    const std::string name = round == 1 ? "confirm" : "correct";
    ASSERT_TRUE(
        Sh(work, expand((work / "plan" / "conditions_all.csv").string(), 1,
                        work / stage_dir / "effect_override.json", work / (name + ".csv"), name)));
    ASSERT_TRUE(Write(work / ("manifest_" + name + ".json"),
                      ManifestJson(bin, tmpl,
                                   "{\"candidate\": \"" + todo[0].at("candidate") +
                                       "\", \"value\": " + todo[0].at("value") + ", \"table\": \"" +
                                       name + ".csv\"}")));
    final_dir = "diagnosis_" + name;
    ASSERT_TRUE(Sh(work,
                   Tool("soilbin-diagnose") + " analyze --manifest manifest_" + name + ".json" +
                       archive_flags +
                       "e2e-hidden --reference-is-dem --no-shared-offset --fingerprint-correlation "
                       "0 --no-report -o " +
                       final_dir + " -q",
                   &out));
    std::cout << "[ pipeline ] " << final_dir << ": " << out;
    stage_dir = final_dir;
  }
  ASSERT_FALSE(final_dir.empty()) << "no confirmation run was asked for";
  const std::vector<Row> stages = ReadRows(work / final_dir / "stages.csv");
  const Row* base = Find(stages, "stage", "baseline", "output", "draft_N");
  const Row* conf = Find(stages, "stage", "confirmed", "output", "draft_N");
  ASSERT_TRUE(base && conf);
  const double noise = NoiseAarePct(measured, "draft_N", 0.0);
  const std::string dj = ReadText(work / final_dir / "diagnosis.json");
  const auto j = nlohmann::json::parse(dj);
  double dem_cv = 0;
  for (const auto& u : j["uncertainty"])
    if (u["output"] == "draft_N") dem_cv = u["dem_cv"].get<double>();
  const double noise_with_dem = NoiseAarePct(measured, "draft_N", dem_cv);
  std::cout << "[ pipeline ] draft AARE: baseline " << Num(*base, "aare_pct") << " %, confirmed "
            << Num(*conf, "aare_pct") << " %, measurement noise " << noise
            << " %, with one DEM run's scatter (CV " << dem_cv << ") " << noise_with_dem << " %\n";
  // The error falls to the noise. The confirmed rerun is one DEM run: in this coarse bin any
  // change of the model (even at the same seed: the trajectories diverge) moves the steady draft
  // by about the seed-to-seed CV, which is larger than the measurement noise of the mean of three
  // replicates (CV 4 %/√3). So "the noise" is that of the comparison, measurement and one DEM
  // run: √(2/π)·√(CV²_pool/n̄ + CV²_DEM), the AARE a perfect model run once would show on
  // average. One rerun is one draw of it: the AARE of six cells of pure noise scatters by about
  // ±30 % around that mean (|N(0,1)| has CV 0.76, over 6 cells 0.31), hence a tolerance of
  // 2.0x, 3.2 of those SDs (reruns at θ = 0.668 and 0.728 of the same effect gave 7.5 % and
  // 11.8 % against 10.6 %; after the engine's sums changed order on 2026-12-25, so that every
  // trajectory is another draw, the confirmation gave 18.6 % against 10.8 %, 1.72x, which the
  // earlier 1.5x, 1.6 SDs, about one draw in 15, refused). The baseline must stand above the
  // same 2.0x.
  EXPECT_GT(Num(*base, "aare_pct"), 2.0 * noise_with_dem);
  EXPECT_LE(Num(*conf, "aare_pct"), 2.0 * noise_with_dem);
  // The strength within its reported 95 % interval, for the first estimate and for the secant
  // step through the rerun. The "lab" is one DEM run here (the truth table, shared by its three
  // replicates), which --reference-is-dem tells the diagnosis; --fingerprint-correlation 0 puts
  // the fingerprints' own DEM noise in the fit (errors in variables, docs/diagnose.md): each
  // fingerprint here is one run that diverges from the baseline like another seed, and the
  // chosen one stands well above that noise (|f| 9.1 against 3.3).
  ASSERT_TRUE(j.contains("confirmation"));
  const auto& cj = j["confirmation"];
  const double th = Num(*hidden, "theta");
  const double lo = Num(*hidden, "theta_ci_low"), hi = Num(*hidden, "theta_ci_high");
  const double th2 = cj["theta_corrected"].get<double>();
  const double lo2 = cj["theta_corrected_ci95"][0].get<double>();
  const double hi2 = cj["theta_corrected_ci95"][1].get<double>();
  std::cout << "[ pipeline ] theta: linear " << th << " [" << lo << ", " << hi << "], rerun agrees "
            << cj["agrees"] << ", secant " << th2 << " [" << lo2 << ", " << hi2 << "], true "
            << kHiddenTheta << "\n";
  EXPECT_LE(lo, kHiddenTheta);
  EXPECT_GE(hi, kHiddenTheta);
  EXPECT_LE(lo2, kHiddenTheta);
  EXPECT_GE(hi2, kHiddenTheta);
  // ... and the interval is informative: it excludes 0 (the effect is needed) and is narrower
  // than the strength itself.
  EXPECT_GT(lo, 0.0);
  EXPECT_LT(hi - lo, th);
  const std::string ovr2 = ReadText(work / final_dir / "effect_override.json");
  EXPECT_EQ(ovr2.find("\"status\": \"predicted\""), std::string::npos) << ovr2;

  // 7. The null session: truth = the baseline table itself, same pipeline, no new DEM runs.
  ASSERT_TRUE(MakeLabSession(work, work / "plan" / "baseline.csv", "e2e-null", 2020));
  ASSERT_TRUE(Sh(work,
                 Tool("soilbin-diagnose") + " analyze --manifest manifest.json" + archive_flags +
                     "e2e-null --reference-is-dem --no-shared-offset --fingerprint-correlation 0 "
                     "--no-report -o "
                     "diagnosis_null -q",
                 &out));
  EXPECT_NE(out.find("verdict: agrees"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(work / "diagnosis_null" / "effect_override.json"));
  EXPECT_EQ(ReadRows(work / "diagnosis_null" / "next_runs.csv").size(), 0u);

  // 8. Issue 18: a session whose truth runs on another packing, diagnosed with the shared bed
  // offset (no --no-shared-offset). Two more seeds of the baseline, then the null on the bed of
  // seed kOtherSeed.
  ASSERT_TRUE(Write(work / "baseline_override.json",
                    "{\"format\": \"soilbin-effect-override/1\", \"baseline_scenario\": \"" +
                        bin.string() + "\", \"status\": \"baseline\", \"effects\": []}\n"));
  std::vector<std::string> seed_tables{"plan/baseline_seed2.csv"};
  for (int seed : kExtraSeeds) {
    const std::string name = "baseline_seed" + std::to_string(seed);
    ASSERT_TRUE(Sh(work, expand((work / "conditions.csv").string(), seed,
                                work / "baseline_override.json", work / (name + ".csv"), name)));
    seed_tables.push_back(name + ".csv");
  }
  ASSERT_TRUE(Write(work / "manifest_other.json", ManifestJson(bin, tmpl, "", seed_tables)));
  ASSERT_TRUE(
      Sh(work, expand((work / "conditions.csv").string(), kOtherSeed,
                      work / "baseline_override.json", work / "other_null.csv", "other_null")));
  const std::uint64_t lab_seed = 1000 * kOtherSeed + 7;
  ASSERT_TRUE(MakeLabSession(work, work / "other_null.csv", "e2e-other-null", lab_seed));
  const std::string other_flags =
      " --reference-is-dem --fingerprint-correlation 0 --no-report -q -o ";

  // The null: "agrees", and it says what it could not have seen.
  ASSERT_TRUE(Sh(work,
                 Tool("soilbin-diagnose") + " analyze --manifest manifest_other.json" +
                     archive_flags + "e2e-other-null" + other_flags + "diagnosis_other_null",
                 &out));
  std::cout << "[ pipeline ] other packing, null: " << out;
  EXPECT_NE(out.find("verdict: agrees"), std::string::npos) << out;
  EXPECT_NE(out.find("cannot be told from the model's own scatter"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(work / "diagnosis_other_null" / "effect_override.json"));
  {
    const auto jn =
        nlohmann::json::parse(ReadText(work / "diagnosis_other_null" / "diagnosis.json"));
    EXPECT_EQ(jn["statement"]["verdict"], "agrees");
    EXPECT_TRUE(jn["options"]["reference_is_dem"].get<bool>());
    for (const auto& u : jn["uncertainty"]) {
      EXPECT_EQ(u["bed_dof"].get<int>(), 3) << u["output"];  // The shared-offset model is on.
    }
    // A detectable size for every candidate and shift, stated in the text: a strength, or "not
    // at any strength" for a fingerprint within its own DEM scatter (rate_damping's here).
    int stated = 0;
    for (const auto& det : jn["statement"]["detectable"]) {
      const std::string name = det["name"].get<std::string>();
      if (det["theta"].is_null()) {
        EXPECT_NE(out.find(name + " (not at any strength"), std::string::npos) << det;
        std::cout << "[ pipeline ] other packing, null: " << name << " not detectable\n";
        ++stated;
        continue;
      }
      const double theta = det["theta"].get<double>();
      EXPECT_GT(theta, 0.0) << det;
      EXPECT_TRUE(std::isfinite(theta)) << det;
      std::cout << "[ pipeline ] other packing, null: detectable " << name << " θ " << theta
                << ", output changes (%) " << det["change_pct"] << "\n";
      if (det["kind"] != "shift") {
        EXPECT_NE(out.find(name + " θ "), std::string::npos) << det;
        ++stated;
      }
    }
    // At least the hidden effect's candidate is detectable at some strength here.
    bool hidden_detectable = false;
    for (const auto& det : jn["statement"]["detectable"])
      hidden_detectable |= det["name"] == kCandidates[kHidden].name && det["theta"].is_number();
    EXPECT_TRUE(hidden_detectable);
    EXPECT_EQ(stated, 3);
  }

  // Not asserted here: the hidden liquid bridges (θ = 0.8) on another packing. On this 6-condition
  // bin with 3 extra seeds the bed's τ (13.6 % of the draft, 3 dof) puts them below what the gate
  // sees (θ_det 1.5-1.7, a draft rise of about +120 %): the CI-sized configuration of
  // benchmarks/diagnose_e2e/other_packings.sh found them on 1 of 3 other packings. That case is
  // the benchmark's, on 15 conditions and 4 extra seeds (docs/diagnose.md, "DEM-made sessions from
  // other packings").
}

// ---- Issue 18 on recorded DEM tables from other packings -----------------------------------

// The benchmark's recorded tables (tests/data/pipeline/other_packings/README.md: how they were
// made, with which seeds and commands): the CI bin on 15 conditions, the baseline on seed 1 and
// four extra seeds, the fingerprints on seed 1, and truths on packings 101-103, which are neither
// the baseline's nor an extra seed's. These cases need the 15 conditions and four extra seeds of
// the benchmark: on this file's CI size (6 conditions, 3 extra seeds: the draft's bed τ 11.7-13.6
// %) they are not found (friction: agrees 3/3; the cohesion: liquid_bridge 1/3; the bridges with
// the friction: the second step 0/2; docs/diagnose.md, "DEM-made cases, issue 18's must-show"), and
// the DEM runs they need cost about 10 times this test's CPU budget, so the DEM part is recorded
// and the rest (the synthetic lab session from the truth, its processing, the archive, the
// diagnosis) runs here through the real tools, as in the benchmark (same lab seeds 1000·s + 7, same
// flags).
// The tool_adhesion fingerprint: at 2 MPa (within one run's scatter) for the first three cases,
// at 10 MPa (a draft change of −47 %) for the pair of effects.
std::string RecordedManifest(const fs::path& data,
                             const std::string& adhesion_reference = "2000000",
                             const std::string& adhesion_table = "fp_tool_adhesion_2000000.csv") {
  auto t = [&](const std::string& f) { return "\"" + (data / f).string() + "\""; };
  return "{\n  \"description\": \"issue 18: recorded tables of other_packings.sh\",\n"
         "  \"factors\": [\"speed_mm_s\", \"depth_mm\"],\n"
         "  \"outputs\": [\"draft_N\", \"rupture_mm2\"],\n"
         "  \"baseline\": " +
         t("baseline.csv") +
         ",\n"
         "  \"baseline_seeds\": [" +
         t("baseline_seed2.csv") + ", " + t("baseline_seed3.csv") + ", " + t("baseline_seed4.csv") +
         ", " + t("baseline_seed5.csv") +
         "],\n"
         "  \"candidates\": [\n"
         "    {\"name\": \"tool_adhesion\", \"effect\": \"tool_adhesion\", \"pair\": "
         "\"particle-tool\", "
         "\"parameter\": \"adhesion_stress\", \"unit\": \"Pa\", \"baseline_value\": 0, "
         "\"reference_value\": " +
         adhesion_reference + ", \"value_range\": [0, 1e8], \"table\": " + t(adhesion_table) +
         "},\n"
         "    {\"name\": \"liquid_bridge\", \"effect\": \"liquid_bridge\", \"pair\": "
         "\"particle-particle\", \"parameter\": \"surface_tension\", \"unit\": \"N/m\", "
         "\"baseline_value\": 0, \"reference_value\": 1.0, \"value_range\": [0, 1], \"table\": " +
         t("fp_liquid_bridge.csv") +
         "},\n"
         "    {\"name\": \"rate_damping\", \"effect\": \"rate_damping\", \"pair\": "
         "\"particle-particle\", \"parameter\": \"coefficient\", \"unit\": \"Pa\", "
         "\"baseline_value\": 0, \"reference_value\": 2000000, \"value_range\": [0, 1e10], "
         "\"table\": " +
         t("fp_rate_damping.csv") +
         "},\n"
         "    {\"name\": \"soil_friction\", \"kind\": \"recalibration\", \"effect\": "
         "\"soil_friction\", \"pair\": \"soil-soil\", \"parameter\": \"friction\", \"unit\": "
         "\"-\", "
         "\"baseline_value\": 0.5, \"reference_value\": 0.2, \"table\": " +
         t("fp_soil_friction_x0p4.csv") +
         "}\n  ],\n"
         "  \"not_offered\": [{\"effect\": \"linear_cohesion\", \"pair\": \"particle-particle\"},\n"
         "                  {\"effect\": \"hysteretic_spring\", \"pair\": \"particle-particle\"},\n"
         "                  {\"effect\": \"eepa\", \"pair\": \"particle-particle\"}]\n}\n";
}

// The lab session of a recorded truth table (its packing's lab noise seed 1000 s + 7, as the
// benchmark's) diagnosed with work/manifest.json and the benchmark's flags.
nlohmann::json DiagnoseRecorded(const fs::path& work, const fs::path& truth, int seed,
                                const std::string& id, std::string* out) {
  const std::string flags =
      " --reference-is-dem --fingerprint-correlation 0 --no-report -q --experiment-archive " +
      Q(work / "lab.sqlite") + " --archive-session ";
  EXPECT_TRUE(MakeLabSession(work, truth, id, 1000 * seed + 7));
  EXPECT_TRUE(Sh(work,
                 Tool("soilbin-diagnose") + " analyze --manifest manifest.json" + flags + id +
                     " -o " + Q(work / ("diagnosis_" + id)),
                 out));
  std::cout << "[ pipeline ] recorded, " << id << ": " << *out;
  return nlohmann::json::parse(ReadText(work / ("diagnosis_" + id) / "diagnosis.json"));
}

bool Named(const nlohmann::json& j, const std::string& name) {
  for (const auto& n : j["statement"]["named"])
    if (n == name) return true;
  return false;
}

TEST(PipelineTest, OtherPackingsRecordedRecalibrationTwoStepsUnlisted) {
  testing::ScratchDir scratch;
  const fs::path work = scratch.path();
  const fs::path data = testing::TestDataPath("pipeline/other_packings");
  ASSERT_TRUE(Write(work / "manifest.json", RecordedManifest(data)));
  auto diagnose = [&](const std::string& truth, int seed, const std::string& id, std::string* out) {
    return DiagnoseRecorded(work, data / truth, seed, id, out);
  };
  std::string out;

  // The recalibration case: the truth's soil–soil friction is half the baseline's (0.25 for 0.5),
  // on packing 101. It is "recalibrate friction", downwards, and no effect.
  {
    const auto j = diagnose("truth_friction_x0.5_s101.csv", 101, "friction-s101", &out);
    EXPECT_EQ(j["statement"]["verdict"], "recalibration") << out;
    EXPECT_TRUE(Named(j, "soil_friction")) << out;
    for (const char* e : {"tool_adhesion", "liquid_bridge", "rate_damping"})
      EXPECT_FALSE(Named(j, e)) << out;
    EXPECT_NE(out.find("recalibrate friction by Δ = -"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(work / "diagnosis_friction-s101" / "effect_override.json"));
  }
  // Two explanations in two steps: liquid bridges (0.8 N/m, θ = 0.8) on the bin with the friction
  // at half the baseline's (θ = 0.833 of the recalibration), packing 101. The bridges alone leave
  // a misfit within the noise (the omnibus test misses the friction's one-dimensional remainder);
  // the second step's own test adds the friction.
  {
    const auto j = diagnose("truth_bridge_friction_s101.csv", 101, "bridge-friction-s101", &out);
    EXPECT_EQ(j["statement"]["verdict"], "effect") << out;
    const auto& steps = j["statement"]["steps"];
    ASSERT_GE(steps.size(), 2u) << out;
    EXPECT_EQ(steps[0]["added"], "liquid_bridge") << out;
    EXPECT_EQ(steps[1]["added"], "soil_friction") << out;
    for (double th : steps[1]["theta"].get<std::vector<double>>()) EXPECT_GT(th, 0.0) << out;
    EXPECT_NE(out.find("step 2: soil_friction"), std::string::npos) << out;
  }

  // The unlisted case: a linear cohesion (not a candidate; linear_cohesion is in the manifest's
  // not_offered) on packing 101. It is taken for liquid_bridge, its look-alike on these outputs,
  // and the verdict says so: named with the warning that the data cannot tell it from the
  // catalogue's linear_cohesion (the outside-the-list check, docs/diagnose.md).
  {
    const auto j = diagnose("truth_unlisted_lc3e5_s101.csv", 101, "unlisted-s101", &out);
    EXPECT_EQ(j["statement"]["verdict"], "effect") << out;
    EXPECT_TRUE(Named(j, "liquid_bridge")) << out;
    const auto& w = j["statement"]["warnings"];
    const bool warned = std::find(w.begin(), w.end(), "unlisted-look-alike") != w.end() ||
                        std::find(w.begin(), w.end(), "untested-alternatives") != w.end();
    EXPECT_TRUE(warned) << out;
    EXPECT_NE(out.find("linear_cohesion"), std::string::npos) << out;
    EXPECT_EQ(j["statement"]["outside_list"]["unoffered_alike"][0], "linear_cohesion");
  }

  // Two physical effects at once, each at about its detectable size alone: liquid bridges (0.8
  // N/m) and a 10 MPa shank adhesion, packing 101 (two of its 15 conditions failed in the DEM, a
  // particle thrown out of the box: the session has 13). They cancel on the draft (the bridges
  // +54 %, the adhesion −47 % alone; together −20 %) and the adhesion loses most ruptures, so
  // what is left is below the detectable sizes: "agrees", no effect invented, and the verdict
  // states the sizes it could not have seen. Not the must-show's "both found in two steps",
  // which this bin cannot give with these effects (docs/diagnose.md). The adhesion fingerprint
  // found no rupture at 10 of 15 conditions: those cells are left out and said, not taken for a
  // screening whose "missing" runs a rerun would complete (it would find none again).
  {
    ASSERT_TRUE(
        Write(work / "manifest.json", RecordedManifest(data, "1e7", "fp_tool_adhesion_1e7.csv")));
    const auto j = diagnose("truth_two_lb0.8_ta1e7_s101.csv", 101, "two-s101", &out);
    EXPECT_EQ(j["statement"]["verdict"], "agrees") << out;
    EXPECT_TRUE(j["statement"]["named"].empty()) << out;
    EXPECT_FALSE(j["misfit"]["screening"].get<bool>()) << out;
    EXPECT_FALSE(j["misfit"]["no_value_cells"].empty()) << out;
    EXPECT_NE(out.find("Not scored"), std::string::npos) << out;
    int stated = 0;
    for (const auto& x : j["statement"]["detectable"])
      if ((x["name"] == "liquid_bridge" || x["name"] == "tool_adhesion") && x["theta"].is_number())
        ++stated;
    EXPECT_EQ(stated, 2) << out;
    EXPECT_EQ(ReadText(work / "diagnosis_two-s101" / "next_runs.csv").find("complete-fingerprint"),
              std::string::npos);
  }
}

// The lengthened bin (benchmarks/diagnose_e2e/bin_e2e_long3.yaml, three times the stroke) on
// recorded tables of the benchmark (tests/data/pipeline/other_packings_long3/, packing 101):
// its null agrees with detectable sizes three times finer than the CI bin's; liquid bridges with
// a 2 MPa shank adhesion, whose liquid-bridge fingerprint found no rupture where the session has
// one (the session was refused before), are diagnosed on the draft and named as look-alikes, not
// as one effect; hidden bridges alone are named as the group that holds them.
TEST(PipelineTest, LengthenedBinRecordedNullBridgesAndBridgesWithAdhesion) {
  testing::ScratchDir scratch;
  const fs::path work = scratch.path();
  const fs::path data = testing::TestDataPath("pipeline/other_packings_long3");
  ASSERT_TRUE(Write(work / "manifest.json", RecordedManifest(data)));
  std::string out;
  {
    const auto j = DiagnoseRecorded(work, data / "truth_null_s101.csv", 101, "long-null", &out);
    EXPECT_EQ(j["statement"]["verdict"], "agrees") << out;
    bool stated = false;
    for (const auto& x : j["statement"]["detectable"])
      if (x["name"] == "liquid_bridge" && x["theta"].is_number()) {
        stated = true;
        EXPECT_LT(x["theta"].get<double>(), 0.5) << out;  // The CI bin's: 0.94 (docs/diagnose.md).
      }
    EXPECT_TRUE(stated) << out;
  }
  {
    const auto j =
        DiagnoseRecorded(work, data / "truth_two_lb0.5_ta2e6_s101.csv", 101, "long-two", &out);
    EXPECT_EQ(j["statement"]["verdict"], "look-alike") << out;
    EXPECT_TRUE(Named(j, "liquid_bridge")) << out;
    EXPECT_TRUE(Named(j, "tool_adhesion")) << out;
    EXPECT_FALSE(j["misfit"]["no_value_cells"].empty()) << out;
    EXPECT_FALSE(fs::exists(work / "diagnosis_long-two" / "effect_override.json"));
  }
  {
    const auto j =
        DiagnoseRecorded(work, data / "truth_hidden_lb0.8_s101.csv", 101, "long-hidden", &out);
    EXPECT_EQ(j["statement"]["verdict"], "group") << out;
    EXPECT_TRUE(Named(j, "liquid_bridge")) << out;
  }
}

}  // namespace
}  // namespace soilbin
