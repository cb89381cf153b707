// soilbin-dem resolution end to end on a tiny bin (tests/data/soil_bin/bin_resolution_tiny.yaml):
// three particle sizes x two seeds, the tables, the figure and a verdict; and the usage errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "soilbin/core/file_util.h"
#include "soilbin/core/strings.h"
#include "test_util.h"

namespace soilbin {
namespace {

using testing::BinaryPath;
using testing::RunCommand;
using testing::ScratchDir;
using testing::TestDataPath;

std::string Tool() { return BinaryPath("soilbin-dem").string(); }
std::string Bin() { return TestDataPath("soil_bin/bin_resolution_tiny.yaml").string(); }

TEST(ResolutionCliTest, UsageErrorsExitTwo) {
  ScratchDir dir;
  std::string out;
  EXPECT_EQ(RunCommand(Tool() + " resolution --help", &out), 0) << out;
  EXPECT_NE(out.find("--diameters-mm"), std::string::npos) << out;
  EXPECT_NE(RunCommand(Tool() + " --help", &out), 2);
  EXPECT_NE(out.find("resolution"), std::string::npos) << out;
  const std::string o = " --output-dir " + (dir / "o").string();
  // Two sizes are not a ladder; a missing flag; a seed twice.
  EXPECT_EQ(RunCommand(Tool() + " resolution " + Bin() +
                           " --speed 600 --depth 30 --diameters-mm "
                           "16 12" +
                           o,
                       &out),
            2)
      << out;
  EXPECT_NE(out.find("three distinct"), std::string::npos) << out;
  EXPECT_EQ(
      RunCommand(Tool() + " resolution " + Bin() + " --depth 30 --diameters-mm 16 14 12" + o, &out),
      2)
      << out;
  EXPECT_EQ(RunCommand(Tool() + " resolution " + Bin() +
                           " --speed 600 --depth 30 --diameters-mm 16 14 12 --seeds 1 1" + o,
                       &out),
            2)
      << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "o" / "resolution.csv"));
}

TEST(ResolutionCliTest, ALadderOfThreeSizesWritesTheTablesTheFigureAndAVerdict) {
  ScratchDir dir;
  std::string out;
  const auto o = dir / "res";
  ASSERT_EQ(RunCommand(Tool() + " resolution " + Bin() +
                           " --speed 600 --depth 30 --diameters-mm 16 14 12 --seeds 1 2"
                           " --output-dir " +
                           o.string(),
                       &out),
            0)
      << out;
  for (const char* f : {"resolution.csv", "resolution_runs.csv", "resolution.md", "resolution.json",
                        "resolution.png", "resolution.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(o / f)) << f;
  }
  auto runs = ReadFileToString(o / "resolution_runs.csv");
  ASSERT_TRUE(runs.ok());
  EXPECT_EQ(Split(Trim(*runs), '\n').size(), 7u) << *runs;  // Header + 3 x 2.
  auto text = ReadFileToString(o / "resolution.json");
  ASSERT_TRUE(text.ok());
  const auto j = nlohmann::json::parse(*text);
  ASSERT_EQ(j["levels"].size(), 3u);
  // Coarse to fine; more particles at the finer sizes; a draft at every level.
  EXPECT_NEAR(j["levels"][0]["diameter_m"].get<double>(), 0.016, 1e-12);
  EXPECT_LT(j["levels"][0]["particles"].get<double>(), j["levels"][2]["particles"].get<double>());
  for (const auto& l : j["levels"]) {
    EXPECT_TRUE(l["draft_mean_N"].is_number()) << l.dump();
    EXPECT_GT(l["draft_mean_N"].get<double>(), 0) << l.dump();
  }
  const std::string verdict = j["draft"]["verdict"].get<std::string>();
  EXPECT_NE(verdict, "not_judged") << j["draft"].dump();
  auto md = ReadFileToString(o / "resolution.md");
  ASSERT_TRUE(md.ok());
  EXPECT_NE(md->find("**steady draft**: " + verdict), std::string::npos) << *md;
  EXPECT_NE(out.find("draft: " + verdict), std::string::npos) << out;

  // A study run again into the same folder resumes: every finished run is read back from its
  // record (the same tables), and a run whose record is another run's (here: its fingerprint
  // altered) is run again.
  auto count = [](const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  const std::string again = Tool() + " resolution " + Bin() +
                            " --speed 600 --depth 30 --diameters-mm 16 14 12 --seeds 1 2"
                            " --output-dir " +
                            o.string();
  ASSERT_EQ(RunCommand(again, &out), 0) << out;
  EXPECT_EQ(count(out, "reused the finished run"), 6u) << out;
  auto runs2 = ReadFileToString(o / "resolution_runs.csv");
  ASSERT_TRUE(runs2.ok());
  EXPECT_EQ(*runs2, *runs);
  const auto record = o / "runs" / "d14mm_s2.json";
  auto rec = ReadFileToString(record);
  ASSERT_TRUE(rec.ok()) << record;
  auto rj = nlohmann::json::parse(*rec);
  rj["fingerprint"] = "another run";
  ASSERT_TRUE(WriteFileAtomically(record, rj.dump()).ok());
  ASSERT_EQ(RunCommand(again, &out), 0) << out;
  EXPECT_EQ(count(out, "reused the finished run"), 5u) << out;
  EXPECT_EQ(count(out, "resolution d14mm_s2: "), 1u) << out;
  auto rec2 = ReadFileToString(record);
  ASSERT_TRUE(rec2.ok());
  EXPECT_EQ(nlohmann::json::parse(*rec2)["fingerprint"],
            nlohmann::json::parse(*rec)["fingerprint"]);
}

}  // namespace
}  // namespace soilbin
