// The 45-run sample session (sample_data/session/) processed and checked against its truth: every
// run's true steady draft (the plateau mean the log was built with) and true rupture area (the
// rendered cavity), and every condition's truth it was drawn from.
#include <gtest/gtest.h>

#include <cmath>

#include "session_test_util.h"
#include "soilbin/archive/processed_session.h"

namespace soilbin::processing {
namespace {

namespace fs = std::filesystem;
using testing::ExpectClose;
using testing::SampleDataPath;
using testing::ScratchDir;

TEST(SessionProcessingTest, SampleSessionRecoversTheTruth) {
  ScratchDir scratch;
  const fs::path session = SampleDataPath(kSample);
  const auto before = Digests(session);
  const auto s = ProcessSession(session, scratch / "out", FastOptions());
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->ok, 45);
  EXPECT_EQ(s->failed, 0);
  EXPECT_EQ(s->conditions.size(), 15u);
  EXPECT_EQ(Digests(session), before) << "the session folder was modified";

  // Run by run against truth.csv: the steady draft within 1 %, the rupture area within 2 %.
  const Rows truth = ReadRows(session / "truth.csv", {"run_id"});
  const Rows runs = ReadRows(scratch / "out/runs.csv", {"run_id"});
  ASSERT_EQ(runs.size(), 45u);
  std::map<std::string, std::vector<double>> draft_by_condition, rupture_by_condition;
  for (const auto& [id, t] : truth) {
    ASSERT_TRUE(runs.count(id)) << id;
    const auto& r = runs.at(id);
    EXPECT_EQ(r.at("status"), "ok") << id << ": " << r.at("note");
    ExpectClose(std::stod(r.at("draft_N")), std::stod(t.at("true_draft_N")), 0.0, 0.01,
                id + " draft");
    ExpectClose(std::stod(r.at("rupture_mm2")), std::stod(t.at("true_rupture_mm2")), 0.0, 0.02,
                id + " rupture");
    const std::string key = t.at("speed_mm_s") + "/" + t.at("depth_mm");
    draft_by_condition[key].push_back(std::stod(t.at("true_draft_N")));
    rupture_by_condition[key].push_back(std::stod(t.at("true_rupture_mm2")));
  }
  // Per condition: the processed mean equals the mean of the run truths (1 %, 2 %), and lies
  // within 4 standard errors of the condition truth the session was generated from (the
  // replicates scatter with the article's SDs).
  const Rows conditions = ReadRows(scratch / "out/conditions.csv", {"speed_mm_s", "depth_mm"});
  const Rows input = ReadRows(session / "truth_conditions.csv", {"speed_mm_s", "depth_mm"});
  ASSERT_EQ(conditions.size(), 15u);
  for (const auto& [key, c] : conditions) {
    ASSERT_TRUE(input.count(key)) << key;
    const auto& in = input.at(key);
    EXPECT_EQ(c.at("draft_N_n"), "3");
    EXPECT_EQ(c.at("rupture_mm2_n"), "3");
    double d = 0, a = 0;
    for (double v : draft_by_condition[key]) d += v / 3;
    for (double v : rupture_by_condition[key]) a += v / 3;
    ExpectClose(std::stod(c.at("draft_N_mean")), d, 0.0, 0.01, key + " draft mean");
    ExpectClose(std::stod(c.at("rupture_mm2_mean")), a, 0.0, 0.02, key + " rupture mean");
    ExpectClose(std::stod(c.at("draft_N_mean")), std::stod(in.at("draft_N")),
                4 * std::stod(in.at("draft_N_sd")) / std::sqrt(3.0), 0.0, key + " draft truth");
    ExpectClose(std::stod(c.at("rupture_mm2_mean")), std::stod(in.at("rupture_mm2")),
                4 * std::stod(in.at("rupture_mm2_sd")) / std::sqrt(3.0) + 0.02 * a, 0.0,
                key + " rupture truth");
    EXPECT_GT(std::stod(c.at("draft_N_sd")), 0.0);
  }
  // The folder is one the archive files.
  const auto loaded = archive::LoadProcessedSession(scratch / "out");
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  EXPECT_EQ(loaded->runs.size(), 45u);
  EXPECT_EQ(loaded->provenance.inputs.size(), 91u);  // Manifest, 45 logs, 45 frames.
}

}  // namespace
}  // namespace soilbin::processing
