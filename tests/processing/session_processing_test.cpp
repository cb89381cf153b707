// Session processing against an independent truth: the synthetic sessions of soilbin-synth carry
// the true steady draft of every log (the plateau mean it was built with) and the true area of
// every photographed cavity, so the processed tables can be checked run by run.
#include "soilbin/processing/session_processing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "session_test_util.h"
#include "soilbin/archive/processed_session.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/sha256.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/synth/session.h"
#include "test_util.h"

namespace soilbin::processing {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

// A small session of 2 conditions x 2 replicates written by the generator.
fs::path SmallSession(const ScratchDir& scratch, int replicates = 2) {
  std::vector<synth::ConditionTruth> c = {{350, 100, 108.3, 3.8, 2385.6, 142.5},
                                          {450, 150, 108.7, 3.2, 3845.3, 162.9}};
  synth::SessionSynthOptions o;
  o.replicates = replicates;
  o.frame_width_px = 640;
  o.frame_height_px = 480;
  o.session_id = "small";
  const fs::path dir = scratch / "session";
  const auto s = synth::WriteSyntheticSession(dir, c, o);
  EXPECT_TRUE(s.ok()) << s.status().ToString();
  return dir;
}

TEST(SessionProcessingTest, ReprocessingGivesByteIdenticalTables) {
  ScratchDir scratch;
  const fs::path session = SmallSession(scratch);
  const auto before = Digests(session);
  ProcessOptions one = FastOptions();
  one.jobs = 1;
  one.figures = true;  // Figures and the report do not change the tables.
  one.report = true;
  one.overlays = true;
  ASSERT_TRUE(ProcessSession(session, scratch / "a", one).ok());
  ProcessOptions two = FastOptions();
  two.processed_at = "2027-01-01T00:00:00Z";
  ASSERT_TRUE(ProcessSession(session, scratch / "b", two).ok());
  for (const char* f : {"runs.csv", "conditions.csv", "session.yaml", "problems.csv"}) {
    const auto a = ReadFileToString(scratch / "a" / f);
    const auto b = ReadFileToString(scratch / "b" / f);
    ASSERT_TRUE(a.ok() && b.ok()) << f;
    EXPECT_EQ(*a, *b) << f << " differs between runs with 1 and 2 jobs";
  }
  EXPECT_EQ(Digests(session), before) << "the session folder was modified";
  // Provenance: every input with its digest, the settings, the version.
  const auto prov = archive::ParseProvenanceJson(
      ReadFileToString(scratch / "b/provenance.json").value(), "provenance.json");
  ASSERT_TRUE(prov.ok()) << prov.status().ToString();
  EXPECT_EQ(prov->processed_at, "2027-01-01T00:00:00Z");
  EXPECT_EQ(prov->inputs.size(), 9u);  // Manifest, 4 logs, 4 frames.
  for (const auto& in : prov->inputs)
    EXPECT_EQ(in.sha256, Sha256File(session / in.path).value()) << in.path;
  EXPECT_NE(prov->settings_json.find("\"steady\""), std::string::npos);
  EXPECT_TRUE(fs::exists(scratch / "a/report.html"));
  EXPECT_TRUE(fs::exists(scratch / "a/figures/v350-d100-r1_draft.svg"));
  EXPECT_TRUE(fs::exists(scratch / "a/figures/replicates.svg"));
  EXPECT_TRUE(fs::exists(scratch / "a/overlays/v350-d100-r1_1.jpg"));
}

TEST(SessionProcessingTest, BadInputsAreReportedAndTheRestProcessed) {
  ScratchDir scratch;
  const fs::path session = SmallSession(scratch, 3);
  // Break the session: an empty log, a frame that is not an image, a run whose log is missing,
  // a duplicate run id, and one excluded run: 350/100 keeps a single replicate, 450/150 none.
  SOILBIN_ASSERT_OK(WriteFileAtomically(session / "logs/broken.csv", ""));
  SOILBIN_ASSERT_OK(WriteFileAtomically(session / "frames/garbage.jpg", "not a JPEG"));
  std::string yaml = ReadFileToString(session / "session.yaml").value();
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto p = yaml.find(from);
    ASSERT_NE(p, std::string::npos) << from;
    yaml.replace(p, from.size(), to);
  };
  const std::string r1_log = ReadRows(session / "truth.csv", {"run_id"})["v350-d100-r1"]["log"];
  const std::string r2_log = ReadRows(session / "truth.csv", {"run_id"})["v350-d100-r2"]["log"];
  const std::string r3_log = ReadRows(session / "truth.csv", {"run_id"})["v350-d100-r3"]["log"];
  const std::string r6_log = ReadRows(session / "truth.csv", {"run_id"})["v450-d150-r3"]["log"];
  replace("log: " + r1_log, "log: logs/broken.csv");
  replace("log: " + r6_log, "log: logs/broken.csv");
  replace("log: " + r2_log, "log: logs/missing.csv");
  replace("frames: [frames/v450-d150-r1.jpg]", "frames: [frames/garbage.jpg]");
  replace("id: v450-d150-r2,", "id: v450-d150-r2, exclude: true, exclude_reason: \"slipped\",");
  yaml +=
      "  - {id: v350-d100-r3, speed_mm_s: 350, depth_mm: 100, replicate: 4, log: " + r3_log + "}\n";
  SOILBIN_ASSERT_OK(WriteFileAtomically(session / "session.yaml", yaml));
  const auto before = Digests(session);

  const auto s = ProcessSession(session, scratch / "out", FastOptions());
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->runs.size(), 6u);  // The duplicate is left out of the tables.
  EXPECT_EQ(s->failed, 4);
  EXPECT_EQ(s->excluded, 1);
  EXPECT_EQ(s->ok, 1);
  EXPECT_EQ(Digests(session), before);
  auto has_problem = [&](const std::string& run, const std::string& text) {
    for (const auto& p : s->problems)
      if ((run.empty() || p.run_id == run) && p.ToString().find(text) != std::string::npos)
        return true;
    return false;
  };
  EXPECT_TRUE(has_problem("v350-d100-r1", "broken.csv"));
  EXPECT_TRUE(has_problem("v350-d100-r2", "missing.csv"));
  EXPECT_TRUE(has_problem("v450-d150-r1", "garbage.jpg"));
  EXPECT_TRUE(has_problem("v350-d100-r3", "duplicate run id"));
  EXPECT_TRUE(has_problem("", "single usable replicate"));
  EXPECT_TRUE(has_problem("", "no usable run")) << "450/150 has no ok run left";

  const Rows runs = ReadRows(scratch / "out/runs.csv", {"run_id"});
  EXPECT_EQ(runs.at("v350-d100-r1").at("status"), "failed");
  EXPECT_EQ(runs.at("v350-d100-r1").at("draft_N"), "");
  EXPECT_EQ(runs.at("v450-d150-r2").at("status"), "excluded");
  EXPECT_EQ(runs.at("v450-d150-r2").at("note"), "slipped");
  EXPECT_EQ(runs.at("v350-d100-r3").at("status"), "ok");
  const Rows conditions = ReadRows(scratch / "out/conditions.csv", {"speed_mm_s", "depth_mm"});
  ASSERT_EQ(conditions.size(), 1u);
  EXPECT_EQ(conditions.at("350/100").at("draft_N_n"), "1");
  EXPECT_EQ(conditions.at("350/100").at("draft_N_sd"), "");
  const Rows problems = ReadRows(scratch / "out/problems.csv", {"where", "run_id", "message"});
  EXPECT_EQ(problems.size(), s->problems.size());
}

TEST(SessionProcessingTest, OutputInsideTheSessionFolderIsRefused) {
  ScratchDir scratch;
  const fs::path session = SmallSession(scratch, 1);
  const auto s = ProcessSession(session, session / "out", FastOptions());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("never written"), std::string::npos);
  EXPECT_FALSE(fs::exists(session / "out"));
}

TEST(SessionProcessingTest, ManifestSettingsBecomeDraftAndFrameOptions) {
  const auto m = LoadSession(testing::SampleDataPath(kSample));
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  const auto d = DraftOptionsFor(*m, {});
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  ASSERT_TRUE(d->channels[0].has_value());
  EXPECT_EQ(d->channels[0]->name, "AI 1/Draft Fx");
  EXPECT_EQ(d->channels[1]->sign, -1.0);
  EXPECT_EQ(d->timing.expected_rate_hz, 100.0);
  EXPECT_TRUE(d->apply_tare);
  EXPECT_EQ(d->tare.duration_s, 0.5);
  const auto f = FrameOptionsFor(*m, {});
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  EXPECT_EQ(f->calibration.aruco.marker_dx_mm, 500.0);
  EXPECT_EQ(f->calibration.aruco.min_markers, 4);
}

}  // namespace
}  // namespace soilbin::processing
