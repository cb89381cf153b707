// Tool-level tests: soilbin-synth writes exports with a known truth, soilbin-draft analyses them.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "soilbin/core/file_util.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/synth/dewesoft_log.h"
#include "test_util.h"

namespace soilbin {
namespace {

using testing::BinaryPath;
using testing::RunCommand;

std::string Q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

std::string Draft() { return Q(BinaryPath("soilbin-draft")); }
std::string Synth() { return Q(BinaryPath("soilbin-synth")); }

// Rows of runs.csv keyed by file name.
std::map<std::string, std::map<std::string, std::string>> ReadRuns(const std::filesystem::path& p) {
  const auto t = io::ReadCsvFile(p);
  EXPECT_TRUE(t.ok()) << t.status().ToString();
  std::map<std::string, std::map<std::string, std::string>> rows;
  if (!t.ok()) return rows;
  for (std::size_t r = 0; r < t->num_rows(); ++r) {
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < t->num_columns(); ++c) row[t->header()[c]] = t->cell(r, c);
    rows[std::filesystem::path(row["file"]).filename().string()] = row;
  }
  return rows;
}

double Num(const std::string& s) { return std::stod(s); }

// The issue's headline: every export variant, noise SD 5 %, spikes and drift, within 0.5 %.
TEST(DraftToolTest, EveryExportVariantWithinHalfPercentOfTruth) {
  testing::ScratchDir dir;
  std::string out;
  ASSERT_EQ(RunCommand(Synth() +
                           " log -q --variant all --speed-mm-s 350,400,450 --depth-mm 150 "
                           "--replicates 2 --draft-n 80 --white-noise 0.049 --lf-noise 0.01 "
                           "--drift 0.02 --spike-rate-hz 1 --seed 100 --out " +
                           Q(dir / "logs"),
                       &out),
            0)
      << out;
  const std::string cmd = Draft() + " -q --no-figures --config " + Q(dir / "logs/channels.json") +
                          " --manifest " + Q(dir / "logs/manifest.csv") + " --out " +
                          Q(dir / "out") + " " + Q(dir / "logs");
  ASSERT_EQ(RunCommand(cmd, &out), 0) << out;
  auto truth = nlohmann::json::parse(*ReadFileToString(dir / "logs/truth.json"));
  const auto runs = ReadRuns(dir / "out/runs.csv");
  ASSERT_EQ(runs.size(), truth.size());
  std::map<std::string, double> worst;
  for (const auto& t : truth) {
    const std::string file = t["file"];
    ASSERT_TRUE(runs.count(file)) << file;
    const auto& row = runs.at(file);
    ASSERT_EQ(row.at("status"), "ok") << file << ": " << row.at("reason");
    const double draft = Num(row.at("draft_N"));
    const double rel = std::abs(draft / t["steady_mean_n"]["draft"].get<double>() - 1.0);
    EXPECT_LT(rel, 0.005) << file;
    worst[t["variant"]] = std::max(worst[t["variant"]], rel);
    // Vertical and lateral over the draft's window: within 1 % of the draft level.
    EXPECT_NEAR(Num(row.at("vertical_N")), t["steady_mean_n"]["vertical"].get<double>(),
                0.01 * t["steady_mean_n"]["draft"].get<double>())
        << file;
    EXPECT_NEAR(Num(row.at("lateral_N")), t["steady_mean_n"]["lateral"].get<double>(),
                0.01 * t["steady_mean_n"]["draft"].get<double>())
        << file;
    // The tare is the recorded offset in the analysis sign (vertical is recorded negative).
    EXPECT_NEAR(Num(row.at("draft_N_tare")), t["tare_offset_n"]["draft"].get<double>(), 0.1);
    EXPECT_NEAR(Num(row.at("vertical_N_tare")), -t["tare_offset_n"]["vertical"].get<double>(), 0.1);
    EXPECT_EQ(row.at("tare_source"), "segment");
    // The window lies on the plateau.
    EXPECT_GE(Num(row.at("window_start_s")), t["plateau_s"][0].get<double>() - 0.02) << file;
    EXPECT_LE(Num(row.at("window_end_s")), t["plateau_s"][1].get<double>() + 0.02) << file;
  }
  EXPECT_EQ(worst.size(), synth::AllExportVariants().size());
  for (const auto& [variant, rel] : worst)
    std::printf("%-28s worst %.3f %%\n", variant.c_str(), 100 * rel);
  // Conditions: one per speed, each with 2 replicates x 12 variants.
  const auto conditions = io::ReadCsvFile(dir / "out/conditions.csv");
  ASSERT_TRUE(conditions.ok());
  EXPECT_EQ(conditions->num_rows(), 3u);
}

TEST(DraftToolTest, FolderRunReportsBadFilesAndProcessesTheRest) {
  testing::ScratchDir dir;
  std::string out;
  ASSERT_EQ(
      RunCommand(Synth() + " log -q --variant csv,txt-tab --replicates 2 --out " + Q(dir / "logs"),
                 &out),
      0)
      << out;
  // A truncated copy, a file with text in a cell, an empty file and a native .dxd.
  const auto good = *ReadFileToString(dir / "logs/run_400_150_r1_csv.csv");
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "logs/truncated.csv",
                                        *synth::Corrupt(good, synth::Corruption::kTruncated)));
  synth::CorruptionSite site;
  SOILBIN_ASSERT_OK(WriteFileAtomically(
      dir / "logs/text.csv", *synth::Corrupt(good, synth::Corruption::kTextInCell, &site)));
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "logs/empty.csv", ""));
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "logs/native.dxd", "binary"));
  const auto before = std::filesystem::last_write_time(dir / "logs/text.csv");
  // The manifest soilbin-synth writes next to the logs is skipped by the folder scan.
  const std::string cmd = Draft() + " --no-figures --config " + Q(dir / "logs/channels.json") +
                          " --manifest " + Q(dir / "logs/manifest.csv") + " --out " +
                          Q(dir / "out") + " " + Q(dir / "logs");
  EXPECT_EQ(RunCommand(cmd, &out), 1) << out;
  EXPECT_NE(
      out.find(fmt::format("text.csv:{}:2 'AI 1/Draft Fx (N)': expected a number", site.line)),
      std::string::npos)
      << out;
  const auto runs = ReadRuns(dir / "out/runs.csv");
  ASSERT_EQ(runs.size(), 8u);
  int ok = 0;
  for (const auto& [file, row] : runs) ok += row.at("status") == "ok";
  EXPECT_EQ(ok, 4);
  EXPECT_NE(runs.at("truncated.csv").at("reason").find("the file looks truncated"),
            std::string::npos);
  EXPECT_NE(runs.at("empty.csv").at("reason").find("empty.csv:1:1: empty file"), std::string::npos);
  EXPECT_NE(runs.at("native.dxd").at("reason").find("MATLAB (*.mat)"), std::string::npos);
  // Inputs are never modified; no temporary files are left in the output.
  EXPECT_EQ(std::filesystem::last_write_time(dir / "logs/text.csv"), before);
  for (const auto& e : std::filesystem::directory_iterator(dir / "out"))
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
}

TEST(DraftToolTest, MisnamedChannelAndUnknownUnitNameLineAndColumn) {
  testing::ScratchDir dir;
  std::string out;
  ASSERT_EQ(RunCommand(Synth() + " log -q --variant csv --out " + Q(dir / "logs"), &out), 0);
  const auto good = *ReadFileToString(dir / "logs/run_400_150_r1_csv.csv");
  SOILBIN_ASSERT_OK(WriteFileAtomically(
      dir / "bad/misnamed.csv", *synth::Corrupt(good, synth::Corruption::kMisnamedChannel)));
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "bad/unit.csv",
                                        *synth::Corrupt(good, synth::Corruption::kUnknownUnit)));
  EXPECT_EQ(RunCommand(Draft() + " --no-figures --draft-channel 'AI 1/Draft Fx' --out " +
                           Q(dir / "out") + " " + Q(dir / "bad"),
                       &out),
            1);
  EXPECT_NE(out.find("misnamed.csv:1:2: no channel 'AI 1/Draft Fx', expected one of"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("closest is column 2 'AI 1/Draft_Fx'"), std::string::npos) << out;
  EXPECT_NE(out.find("unit.csv:1:2 'AI 1/Draft Fx': unknown unit 'kp2', expected a force unit"),
            std::string::npos)
      << out;
}

TEST(DraftToolTest, FiguresAreWrittenAsPngAndSvg) {
  testing::ScratchDir dir;
  std::string out;
  ASSERT_EQ(RunCommand(Synth() + " log -q --variant mat5 --out " + Q(dir / "logs"), &out), 0);
  ASSERT_EQ(RunCommand(Draft() + " -q --keep-scripts --config " + Q(dir / "logs/channels.json") +
                           " --speed-mm-s 400 --depth-mm 150 --out " + Q(dir / "out") + " " +
                           Q(dir / "logs/run_400_150_r1_mat5.mat"),
                       &out),
            0)
      << out;
  const auto png = ReadFileToString(dir / "out/figures/run_400_150_r1_mat5.mat.png");
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png->substr(1, 3), "PNG");
  const auto svg = ReadFileToString(dir / "out/figures/run_400_150_r1_mat5.mat.svg");
  ASSERT_TRUE(svg.ok());
  EXPECT_NE(svg->find("steady window"), std::string::npos);
  EXPECT_NE(svg->find("tare segment"), std::string::npos);
  EXPECT_NE(svg->find("+/-5 % of the running average"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "out/figures/run_400_150_r1_mat5.mat.gp"));
  const auto json = nlohmann::json::parse(*ReadFileToString(dir / "out/runs.json"));
  EXPECT_EQ(json["runs"][0]["status"], "ok");
  EXPECT_EQ(json["runs"][0]["condition"]["speed_mm_s"], 400.0);
  EXPECT_EQ(json["steady_definition"]["tolerance"], 0.05);
}

TEST(DraftToolTest, PlantedReplicateOutlierIsFlagged) {
  testing::ScratchDir dir;
  std::string out;
  ASSERT_EQ(RunCommand(Synth() +
                           " log -q --variant csv --replicates 5 --replicate-sd 0.01 "
                           "--outlier-fraction 0.15 --out " +
                           Q(dir / "logs"),
                       &out),
            0);
  ASSERT_EQ(RunCommand(Draft() + " -q --no-figures --config " + Q(dir / "logs/channels.json") +
                           " --manifest " + Q(dir / "logs/manifest.csv") + " --out " +
                           Q(dir / "out") + " " + Q(dir / "logs"),
                       &out),
            0)
      << out;
  const auto runs = ReadRuns(dir / "out/runs.csv");
  ASSERT_EQ(runs.size(), 5u);
  for (const auto& [file, row] : runs)
    EXPECT_EQ(row.at("outlier"), file == "run_400_150_r1_csv.csv" ? "true" : "false") << file;
  const auto c = io::ReadCsvFile(dir / "out/conditions.csv");
  ASSERT_TRUE(c.ok());
  ASSERT_EQ(c->num_rows(), 1u);
  EXPECT_NE(c->cell(0, *c->ColumnIndex("outliers")).find("run_400_150_r1_csv.csv"),
            std::string::npos);
  EXPECT_EQ(c->cell(0, *c->ColumnIndex("draft_N_n")), "5");
}

TEST(DraftToolTest, ZeroFileTareAndFlaggedRun) {
  testing::ScratchDir dir;
  std::string out;
  ASSERT_EQ(RunCommand(Synth() + " log -q --variant csv --out " + Q(dir / "logs"), &out), 0);
  // A zero recording: the tool at rest, offsets 10, -5, 2 N.
  std::string zero = "Time (s),AI 1/Draft Fx (N),AI 2/Vertical Fz (N),AI 3/Side Fy (N)\n";
  for (int i = 0; i < 100; ++i) zero += fmt::format("{:.2f},10,-5,2\n", 0.01 * i);
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "zero.csv", zero));
  // A run that never settles: the draft rises linearly.
  std::string ramp = "Time (s),AI 1/Draft Fx (N)\n";
  for (int i = 0; i < 400; ++i)
    ramp += fmt::format("{:.2f},{:.3f}\n", 0.01 * i, i < 50 ? 0.0 : 0.5 * (i - 50));
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "ramp/ramp.csv", ramp));
  ASSERT_EQ(RunCommand(Draft() + " -q --no-figures --config " + Q(dir / "logs/channels.json") +
                           " --manifest " + Q(dir / "logs/manifest.csv") + " --zero-file " +
                           Q(dir / "zero.csv") + " --out " + Q(dir / "out") + " " + Q(dir / "logs"),
                       &out),
            0)
      << out;
  auto runs = ReadRuns(dir / "out/runs.csv");
  ASSERT_EQ(runs.size(), 1u);
  const auto& row = runs.begin()->second;
  EXPECT_EQ(row.at("tare_source"), "zero-file");
  EXPECT_DOUBLE_EQ(Num(row.at("draft_N_tare")), 10.0);
  EXPECT_DOUBLE_EQ(Num(row.at("vertical_N_tare")), 5.0);  // Sign -1 applied.
  // The real offset is 12.5 N, the zero file says 10: the draft is 2.5 N high, as it must be.
  EXPECT_NEAR(Num(row.at("draft_N")), 102.5, 0.6);
  EXPECT_EQ(RunCommand(Draft() + " --no-figures --draft-channel 'AI 1/Draft Fx' --out " +
                           Q(dir / "out2") + " " + Q(dir / "ramp/ramp.csv"),
                       &out),
            0)
      << out;
  runs = ReadRuns(dir / "out2/runs.csv");
  EXPECT_EQ(runs.at("ramp.csv").at("status"), "flagged");
  EXPECT_NE(runs.at("ramp.csv").at("reason").find("no window of at least 0.500 s"),
            std::string::npos);
  EXPECT_EQ(runs.at("ramp.csv").at("draft_N"), "");
  EXPECT_NE(out.find("flagged"), std::string::npos);
}

TEST(DraftToolTest, GoldenTxtExport) {
  // tests/data/draft: a soilbin-synth txt-tab export (400 mm/s, seed 400) and its truth.
  testing::ScratchDir dir;
  std::string out;
  const auto data = testing::TestDataPath("draft/golden_400_150_r1_txt-tab.txt");
  const auto truth = nlohmann::json::parse(
      *ReadFileToString(testing::TestDataPath("draft/golden_400_150_r1_txt-tab.truth.json")));
  ASSERT_EQ(RunCommand(Draft() +
                           " -q --no-figures --draft-channel 'AI 1/Draft Fx' "
                           "--vertical-channel 'AI 2/Vertical Fz' --vertical-sign -1 "
                           "--out " +
                           Q(dir / "out") + " " + Q(data),
                       &out),
            0)
      << out;
  const auto runs = ReadRuns(dir / "out/runs.csv");
  const auto& row = runs.at("golden_400_150_r1_txt-tab.txt");
  testing::ExpectClose(Num(row.at("draft_N")), truth["steady_mean_n"]["draft"], 0.0, 0.005,
                       "draft");
  testing::ExpectClose(Num(row.at("vertical_N")), truth["steady_mean_n"]["vertical"], 0.0, 0.02,
                       "vertical");
  EXPECT_EQ(row.at("samples"), "457");
  EXPECT_EQ(row.at("rate_hz"), "100");
  EXPECT_EQ(row.at("lateral_N"), "");
}

TEST(DraftToolTest, RerunWithTheOutputInsideTheInputFolder) {
  testing::ScratchDir dir;
  std::string out;
  ASSERT_EQ(
      RunCommand(Synth() + " log -q --variant csv --replicates 2 --out " + Q(dir / "logs"), &out),
      0);
  const std::string cmd = Draft() + " -q --no-figures --config " + Q(dir / "logs/channels.json") +
                          " --manifest " + Q(dir / "logs/manifest.csv") + " --out " +
                          Q(dir / "logs/results") + " " + Q(dir / "logs");
  ASSERT_EQ(RunCommand(cmd, &out), 0) << out;
  ASSERT_EQ(RunCommand(cmd, &out), 0) << out;  // Its own runs.csv is not read as a log.
  EXPECT_EQ(ReadRuns(dir / "logs/results/runs.csv").size(), 2u);
}

TEST(DraftToolTest, SampleDataMatchesItsTruth) {
  testing::ScratchDir dir;
  std::string out;
  const auto data = testing::SampleDataPath("draft");
  ASSERT_EQ(RunCommand(Draft() + " -q --no-figures --config " + Q(data / "channels.json") +
                           " --manifest " + Q(data / "manifest.csv") + " --out " + Q(dir / "out") +
                           " " + Q(data),
                       &out),
            0)
      << out;
  const auto truth = nlohmann::json::parse(*ReadFileToString(data / "truth.json"));
  const auto runs = ReadRuns(dir / "out/runs.csv");
  ASSERT_EQ(runs.size(), truth.size());
  for (const auto& t : truth) {
    const auto& row = runs.at(t["file"].get<std::string>());
    EXPECT_EQ(row.at("replicate"), std::to_string(t["replicate"].get<int>()));
    testing::ExpectClose(Num(row.at("draft_N")), t["steady_mean_n"]["draft"], 0.0, 0.005,
                         t["file"]);
  }
  const auto c = io::ReadCsvFile(dir / "out/conditions.csv");
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->num_rows(), 2u);
}

TEST(DraftToolTest, UsageErrorsExitWithTwo) {
  std::string out;
  EXPECT_EQ(RunCommand(Draft() + " --help", &out), 0);
  EXPECT_NE(out.find("--draft-channel"), std::string::npos);
  EXPECT_EQ(RunCommand(Draft() + " --no-such-flag x", &out), 2);
  EXPECT_EQ(RunCommand(Draft() + " --out /tmp/x /nonexistent/file.csv --draft-channel a", &out), 2);
  EXPECT_EQ(RunCommand(Draft() + " --out /tmp/x some.csv", &out), 2);  // No draft channel.
  EXPECT_NE(out.find("no draft channel"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(Draft() + " --draft-channel a --tolerance 2 --out /tmp/x a.csv", &out), 2);
  EXPECT_NE(out.find("tolerance"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(Synth() + " nope", &out), 2);
  EXPECT_EQ(RunCommand(Synth() + " --help", &out), 0);
  EXPECT_NE(out.find("log"), std::string::npos);
  EXPECT_EQ(RunCommand(Synth() + " log --variant xlsx --out /tmp/x", &out), 2);
}

TEST(DraftToolTest, AFlagOfTheOtherCommandIsAUsageErrorNamingIt) {
  testing::ScratchDir dir;
  std::string out;
  // --config belongs to the lab-log command, --list to dem-traces.
  EXPECT_EQ(RunCommand(
                Draft() + " dem-traces --list l.csv --out " + Q(dir / "s.csv") + " --config c.json",
                &out),
            2);
  EXPECT_NE(out.find("usage error"), std::string::npos) << out;
  EXPECT_NE(out.find("--config"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(Draft() + " --draft-channel a --list l.csv --out " + Q(dir / "o") + " " +
                           Q(testing::SampleDataPath("draft/run_350_150_r1_csv.csv")),
                       &out),
            2);
  EXPECT_NE(out.find("--list"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "o"));  // Nothing ran.
}

TEST(DraftToolTest, ConfigErrorsNameTheFileAndPlace) {
  testing::ScratchDir dir;
  std::string out;
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "bad.json",
                                        "{\n  \"channels\": {\n    \"draft\": "
                                        "{\"name\": \"x\",}\n  }\n}\n"));
  EXPECT_EQ(
      RunCommand(Draft() + " --config " + Q(dir / "bad.json") + " --out " + Q(dir / "o") + " x.csv",
                 &out),
      2);
  EXPECT_NE(out.find("bad.json:3:"), std::string::npos) << out;
  SOILBIN_ASSERT_OK(WriteFileAtomically(
      dir / "sign.json", R"({"channels": {"draft": {"name": "AI 1/Draft Fx", "sign": 2}}})"));
  EXPECT_EQ(RunCommand(
                Draft() + " --config " + Q(dir / "sign.json") + " --out " + Q(dir / "o") + " x.csv",
                &out),
            2);
  EXPECT_NE(out.find("sign.json:1:58: channels.draft.sign: expected one of 1, -1, found 2"),
            std::string::npos)
      << out;
  SOILBIN_ASSERT_OK(WriteFileAtomically(
      dir / "key.json", R"({"channels": {"draft": {"name": "a"}}, "steady": {"tolerence": 0.1}})"));
  EXPECT_EQ(
      RunCommand(Draft() + " --config " + Q(dir / "key.json") + " --out " + Q(dir / "o") + " x.csv",
                 &out),
      2);
  EXPECT_NE(out.find("key.json:1:51: steady.tolerence: unknown key 'tolerence', expected one of"),
            std::string::npos)
      << out;
  // A manifest with text where a speed belongs names its line and column.
  SOILBIN_ASSERT_OK(
      WriteFileAtomically(dir / "m.csv", "file,speed_mm_s,depth_mm\na.csv,fast,100\n"));
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "a.csv", "Time (s),F (N)\n0,1\n0.01,2\n"));
  EXPECT_EQ(RunCommand(Draft() + " --no-figures --draft-channel F --manifest " + Q(dir / "m.csv") +
                           " --out " + Q(dir / "o") + " " + Q(dir / "a.csv"),
                       &out),
            1);
  EXPECT_NE(out.find("m.csv:2:2 'speed_mm_s': expected a number, found 'fast'"), std::string::npos)
      << out;
}

}  // namespace
}  // namespace soilbin
