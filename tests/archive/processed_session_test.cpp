#include "soilbin/archive/processed_session.h"

#include <gtest/gtest.h>

#include "archive_test_util.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/sha256.h"
#include "test_util.h"

namespace soilbin::archive {
namespace {

namespace fs = std::filesystem;

std::string LoadError(const fs::path& folder) {
  const auto r = LoadProcessedSession(folder);
  EXPECT_FALSE(r.ok());
  return r.ok() ? "" : r.status().message();
}

TEST(ProcessedSessionTest, EmbeddedSchemasAreTheDataSchemaFiles) {
  EXPECT_EQ(RunsTableSchemaJson(),
            *ReadFileToString(testing::SourcePath("data_schema/session_runs.schema.json")));
  EXPECT_EQ(ConditionsTableSchemaJson(),
            *ReadFileToString(testing::SourcePath("data_schema/session_conditions.schema.json")));
}

TEST(ProcessedSessionTest, LoadsTheExample) {
  const auto s = LoadProcessedSession(testing::SampleDataPath("archive_example"));
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->manifest.session.id, "2025-06-12-bayer-shank");
  EXPECT_EQ(s->responses, (std::vector<std::string>{"draft_N", "rupture_mm2"}));
  ASSERT_EQ(s->runs.size(), 45u);
  EXPECT_EQ(s->runs[0].run_id, "v350-d100-r1");
  EXPECT_EQ(s->runs[0].values[0].value, 105.35);
  int excluded = 0, failed = 0;
  for (const auto& r : s->runs) {
    excluded += r.status == RunStatus::kExcluded;
    failed += r.status == RunStatus::kFailed;
  }
  EXPECT_EQ(excluded, 1);
  EXPECT_EQ(failed, 1);
  ASSERT_EQ(s->conditions.size(), 15u);
  // Table 6: 350 mm/s, 100 mm: 108.3 N (SD 3.8, n 3).
  EXPECT_EQ(s->conditions[0].stats[0].response, "draft_N");
  EXPECT_EQ(s->conditions[0].stats[0].mean, 108.3);
  testing::ExpectClose(*s->conditions[0].stats[0].sd, 3.8, 0.01);
  EXPECT_EQ(s->conditions[0].stats[0].n, 3);
  EXPECT_EQ(s->provenance.inputs.size(), 91u);  // The manifest, 45 logs, 45 frames.
  EXPECT_EQ(s->manifest_sha256,
            *Sha256File(testing::SampleDataPath("archive_example/session.yaml")));
}

TEST(ProcessedSessionTest, FormatRoundTripsThroughLoad) {
  testing::ScratchDir dir;
  const auto s = LoadProcessedSession(testing::SampleDataPath("archive_example"));
  ASSERT_TRUE(s.ok());
  SOILBIN_ASSERT_OK(WriteProcessedSession(dir / "again", s->manifest_yaml, s->responses, s->runs,
                                          s->conditions, s->provenance));
  const auto back = LoadProcessedSession(dir / "again");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->runs.size(), s->runs.size());
  for (std::size_t i = 0; i < s->runs.size(); ++i) {
    EXPECT_EQ(back->runs[i].note, s->runs[i].note);
    EXPECT_EQ(back->runs[i].values[1].value, s->runs[i].values[1].value);
  }
  EXPECT_EQ(back->conditions[3].stats[1].sd, s->conditions[3].stats[1].sd);
  EXPECT_EQ(back->provenance.settings_json, s->provenance.settings_json);
}

TEST(ProcessedSessionTest, MakeProvenanceDigestsEveryExistingInput) {
  const fs::path manifest_path = testing::TestDataPath("session/session.yaml");
  const auto m = session::LoadSessionManifest(manifest_path);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  const auto p = MakeProvenance(*m, R"({"tare": {"duration_s": 0.5}})", "2025-06-12T19:30:00Z");
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_EQ(p->processed_at, "2025-06-12T19:30:00Z");
  EXPECT_EQ(p->settings_json, R"({"tare":{"duration_s":0.5}})");
  EXPECT_FALSE(p->soilbin_version.empty());
  // The manifest, 4 logs, 2 frames and 1 video, sorted by path.
  std::vector<std::string> paths;
  for (const auto& f : p->inputs) paths.push_back(f.path);
  EXPECT_EQ(paths, (std::vector<std::string>{"frames/r1.jpg", "frames/r2.jpg", "logs/r1.txt",
                                             "logs/r2.txt", "logs/r3.txt", "logs/r4.txt",
                                             "session.yaml", "video/r3.mp4"}));
  std::string out;
  ASSERT_EQ(testing::RunCommand("cd '" + manifest_path.parent_path().string() +
                                    "' && sha256sum frames/r1.jpg logs/r3.txt session.yaml",
                                &out),
            0);
  EXPECT_NE(out.find(p->inputs[0].sha256 + "  frames/r1.jpg"), std::string::npos) << out;
  EXPECT_NE(out.find(p->inputs[4].sha256 + "  logs/r3.txt"), std::string::npos) << out;
  EXPECT_NE(out.find(p->inputs[6].sha256 + "  session.yaml"), std::string::npos) << out;
  const auto bad = MakeProvenance(*m, "[1, 2]");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("expected a JSON object"), std::string::npos);
}

TEST(ProcessedSessionTest, MissingFolderOrFile) {
  testing::ScratchDir dir;
  EXPECT_NE(LoadError(dir / "nowhere").find("not a folder, expected a processed-session folder"),
            std::string::npos);
  const fs::path p = CopyExample(dir);
  fs::remove(p / "provenance.json");
  EXPECT_NE(LoadError(p).find("no provenance.json, expected session.yaml, runs.csv, "
                              "conditions.csv and provenance.json"),
            std::string::npos);
}

TEST(ProcessedSessionTest, RunsTableViolatesItsSchema) {
  testing::ScratchDir dir;
  const fs::path p = CopyExample(dir);
  Edit(p / "runs.csv", "v350-d100-r2,350,100,2,ok,,106.96", "v350-d100-r2,350,100,2,done,,10x");
  const std::string m = LoadError(p);
  EXPECT_NE(m.find("runs.csv:3:5 'status': found 'done', expected one of"), std::string::npos) << m;
  EXPECT_NE(m.find("runs.csv:3:7 'draft_N': found '10x', expected a number"), std::string::npos)
      << m;
}

TEST(ProcessedSessionTest, RunsDisagreeWithTheManifest) {
  testing::ScratchDir dir;
  {
    const fs::path p = CopyExample(dir, "a");
    Edit(p / "runs.csv", "v350-d150-r1,350,150", "v350-d150-r1,350,175");
    EXPECT_NE(LoadError(p).find("runs.csv:5: run 'v350-d150-r1' has depth_mm 175, the manifest ("),
              std::string::npos)
        << LoadError(p);
  }
  {
    const fs::path p = CopyExample(dir, "b");
    Edit(p / "runs.csv", "v350-d150-r1,", "v350-d150-r9,");
    const std::string m = LoadError(p);
    EXPECT_NE(m.find("runs.csv:5: run 'v350-d150-r9' is not in the manifest"), std::string::npos)
        << m;
  }
  {
    const fs::path p = CopyExample(dir, "c");
    Edit(p / "runs.csv", "v450-d250-r3,450,250,3,excluded", "v450-d250-r3,450,250,3,ok");
    const std::string m = LoadError(p);
    EXPECT_NE(m.find("run 'v450-d250-r3' has status ok, but the manifest"), std::string::npos) << m;
    EXPECT_NE(m.find("expected status excluded"), std::string::npos) << m;
  }
  {
    const fs::path p = CopyExample(dir, "d");
    const std::string text = *ReadFileToString(p / "runs.csv");
    const std::size_t start = text.find("v400-d100-r1,");
    ASSERT_NE(start, std::string::npos);
    const std::size_t end = text.find('\n', start);
    Edit(p / "runs.csv", text.substr(start, end - start + 1), "");
    const std::string m = LoadError(p);
    EXPECT_NE(m.find("1 manifest run(s) have no row: v400-d100-r1"), std::string::npos) << m;
  }
}

TEST(ProcessedSessionTest, ConditionsTableProblems) {
  testing::ScratchDir dir;
  {
    const fs::path p = CopyExample(dir, "a");
    // 350 mm/s, 200 mm has 2 ok runs (one failed): n = 3 cannot be right.
    Edit(p / "conditions.csv", "350,200,116.08,3.90323,2,", "350,200,116.08,3.90323,3,");
    const std::string m = LoadError(p);
    EXPECT_NE(m.find("conditions.csv:5: draft_N_n = 3, but only 2 run(s) at speed 350 mm/s, "
                     "depth 200 mm have status ok"),
              std::string::npos)
        << m;
  }
  {
    const fs::path p = CopyExample(dir, "b");
    Edit(p / "conditions.csv", "rupture_mm2_n", "rupture_mm2_count");
    const std::string m = LoadError(p);
    EXPECT_NE(m.find("conditions.csv:1: missing column 'rupture_mm2_n'"), std::string::npos) << m;
  }
  {
    const fs::path p = CopyExample(dir, "c");
    Edit(p / "conditions.csv", "350,100,108.3,3.80146,3", "350,100,108.3,,3");
    const std::string m = LoadError(p);
    EXPECT_NE(m.find("conditions.csv:2:4 'draft_N_sd': empty, expected the SD of 3 replicates"),
              std::string::npos)
        << m;
  }
  {
    const fs::path p = CopyExample(dir, "d");
    Edit(p / "conditions.csv", "350,100,108.3", "350,105,108.3");
    const std::string m = LoadError(p);
    EXPECT_NE(m.find("conditions.csv:2: condition speed 350 mm/s, depth 105 mm has no run in the "
                     "manifest"),
              std::string::npos)
        << m;
  }
}

TEST(ProcessedSessionTest, ProvenanceProblems) {
  testing::ScratchDir dir;
  {
    const fs::path p = CopyExample(dir, "a");
    Edit(p / "session.yaml", "operator: A. Sedara", "operator: B. Sedara");
    const std::string m = LoadError(p);
    EXPECT_NE(m.find("the recorded SHA-256 of session.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("the manifest was edited after processing"), std::string::npos) << m;
  }
  {
    const fs::path p = CopyExample(dir, "b");
    Edit(p / "provenance.json", "\"sha256\": \"", "\"sha256\": \"Z");
    const std::string m = LoadError(p);
    EXPECT_NE(m.find("provenance.json: inputs[0].sha256: expected 64 lowercase hex digits"),
              std::string::npos)
        << m;
  }
  const auto no_settings =
      ParseProvenanceJson(R"({"soilbin_version": "0.1.0", "inputs": []})", "p.json");
  ASSERT_FALSE(no_settings.ok());
  EXPECT_NE(no_settings.status().message().find("p.json: settings: expected a JSON object"),
            std::string::npos);
  const auto syntax = ParseProvenanceJson("{\"soilbin_version\": ", "p.json");
  ASSERT_FALSE(syntax.ok());
  EXPECT_NE(syntax.status().message().find("p.json: JSON syntax error at byte"), std::string::npos);
}

TEST(ProcessedSessionTest, ANumberPastTheDoubleRangeIsAnErrorNotAnException) {
  // nlohmann throws out_of_range.406 (not parse_error) for 1e999; it used to escape.
  const auto big = ParseProvenanceJson(
      "{\"soilbin_version\": \"0.1.0\",\n \"settings\": {\"tare\": 1e999}, \"inputs\": []}",
      "p.json");
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.status().code(), StatusCode::kParseError);
  EXPECT_NE(big.status().message().find("p.json:2:23: invalid JSON"), std::string::npos)
      << big.status().message();
  const auto m = session::LoadSessionManifest(testing::TestDataPath("session/session.yaml"));
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  const auto settings = MakeProvenance(*m, R"({"tare": 1e999})");
  ASSERT_FALSE(settings.ok());
  EXPECT_EQ(settings.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(settings.status().message().find("provenance settings: invalid JSON"),
            std::string::npos)
      << settings.status().message();
}

}  // namespace
}  // namespace soilbin::archive
