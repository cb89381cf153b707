// Tool-level tests: run the built soilbin-rupture on synthetic frames it writes itself, on
// broken inputs, and on digitised boundaries, and check exit codes, messages and outputs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "soilbin/core/file_util.h"
#include "soilbin/core/strings.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/io/table_schema.h"
#include "test_util.h"

namespace soilbin {
namespace {

namespace fs = std::filesystem;
using soilbin::testing::BinaryPath;
using soilbin::testing::RunCommand;
using soilbin::testing::ScratchDir;

std::string Tool() { return BinaryPath("soilbin-rupture").string(); }

// Rows of a simple CSV (no quoted commas in the fields read here) as name -> value maps.
std::vector<std::map<std::string, std::string>> ReadRows(const fs::path& path) {
  auto text = ReadFileToString(path);
  SOILBIN_CHECK(text.ok()) << text.status().ToString();
  std::istringstream in(*text);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (auto f : Split(line, ',')) header.emplace_back(f);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    // Keep quoted error messages whole.
    std::vector<std::string> cells;
    std::string cur;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        cells.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    cells.push_back(cur);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

double Num(const std::map<std::string, std::string>& row, const std::string& key) {
  auto v = ParseDouble(row.at(key));
  SOILBIN_CHECK(v.has_value()) << key << " = '" << row.at(key) << "'";
  return *v;
}

TEST(RuptureToolTest, HelpAndUsageErrors) {
  std::string out;
  EXPECT_EQ(RunCommand(Tool() + " --help", &out), 0);
  EXPECT_NE(out.find("analyze"), std::string::npos);
  EXPECT_EQ(RunCommand(Tool() + " analyze --help", &out), 0);
  EXPECT_NE(out.find("--settings"), std::string::npos);
  EXPECT_EQ(RunCommand(Tool() + " bogus", &out), 2);
  EXPECT_EQ(RunCommand(Tool() + " analyze --no-such-flag", &out), 2);
  ScratchDir dir;
  EXPECT_EQ(RunCommand(Tool() + " analyze -o " + (dir / "o").string() + " x.jpg", &out), 2);
  EXPECT_NE(out.find("--settings is required"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(Tool() + " synth -o " + dir.path().string() + " --count 0", &out), 2);
  // A flag of another subcommand is refused by name, before anything runs.
  EXPECT_EQ(RunCommand(Tool() + " analyze -o " + (dir / "o").string() + " --count 3 x.jpg", &out),
            2);
  EXPECT_NE(out.find("--count is not a flag of `soilbin-rupture analyze` (it belongs to: synth)"),
            std::string::npos)
      << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "o"));
}

// The synth subcommand writes frames with known truth; analyze must recover it: area within
// 1 %, width and depth within 2 mm, cameras up to 20 degrees off square.
TEST(RuptureToolTest, SynthThenAnalyzeRecoversTheTruth) {
  ScratchDir dir;
  const fs::path frames = dir / "run_A";
  const fs::path out = dir / "out";
  std::string log;
  ASSERT_EQ(RunCommand(Tool() + " synth -q -o " + frames.string() +
                           " --count 3 --width 1400 --height 933 --seed 11",
                       &log),
            0)
      << log;
  ASSERT_EQ(RunCommand(Tool() + " analyze -q --jobs 2 -s " + (frames / "settings.json").string() +
                           " -o " + out.string() + " " + frames.string(),
                       &log),
            0)
      << log;
  const auto truth = ReadRows(frames / "truth.csv");
  const auto rows = ReadRows(out / "frames.csv");
  ASSERT_EQ(truth.size(), 3u);
  ASSERT_EQ(rows.size(), 3u);
  std::vector<double> areas;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].at("status"), "ok") << rows[i].at("error");
    EXPECT_EQ(rows[i].at("frame"), truth[i].at("frame"));
    EXPECT_EQ(rows[i].at("run"), "run_A");
    const double a = Num(rows[i], "area_mm2"), a0 = Num(truth[i], "true_area_mm2");
    EXPECT_LT(std::abs(a / a0 - 1), 0.01) << rows[i].at("frame") << ": " << a << " vs " << a0;
    EXPECT_NEAR(Num(rows[i], "width_mm"), Num(truth[i], "true_width_mm"), 2.0);
    EXPECT_NEAR(Num(rows[i], "depth_mm"), Num(truth[i], "true_depth_mm"), 2.0);
    EXPECT_EQ(rows[i].at("markers_found"), "0 1 2 3");
    areas.push_back(a);
    EXPECT_TRUE(fs::exists(out / "overlays" / "run_A" / (rows[i].at("frame") + ".jpg")));
    EXPECT_TRUE(fs::exists(out / "boundaries" / "run_A" / (rows[i].at("frame") + "_boundary.csv")));
  }
  EXPECT_TRUE(fs::exists(out / "overlays" / "run_A_contact.jpg"));
  // Per-run mean and SD.
  const auto runs = ReadRows(out / "runs.csv");
  ASSERT_EQ(runs.size(), 1u);
  const double mean = (areas[0] + areas[1] + areas[2]) / 3;
  EXPECT_NEAR(Num(runs[0], "area_mean_mm2"), mean, 0.01);
  double ss = 0;
  for (double a : areas) ss += (a - mean) * (a - mean);
  EXPECT_NEAR(Num(runs[0], "area_sd_mm2"), std::sqrt(ss / 2), 0.01);
  // JSON mirrors the tables.
  auto text = ReadFileToString(out / "results.json");
  ASSERT_TRUE(text.ok());
  const auto doc = nlohmann::json::parse(*text);
  EXPECT_EQ(doc["frames_failed"], 0);
  EXPECT_EQ(doc["runs"][0]["frame_results"].size(), 3u);
  EXPECT_NEAR(doc["runs"][0]["area_mean_mm2"].get<double>(), mean, 0.01);
}

// A folder with good and broken frames: every broken frame is an error naming the file and
// what was expected, the exit code is 1, and the good frames are still analysed.
TEST(RuptureToolTest, BrokenFramesFailAloneAndTheRestGoOn) {
  ScratchDir dir;
  const fs::path frames = dir / "session";
  std::string log;
  ASSERT_EQ(RunCommand(Tool() + " synth -q -o " + frames.string() +
                           " --count 1 --width 1000 --height 667 --seed 3",
                       &log),
            0)
      << log;
  SOILBIN_ASSERT_OK(WriteFileAtomically(frames / "corrupt.jpg", "\xFF\xD8 not really a jpeg"));
  SOILBIN_ASSERT_OK(WriteFileAtomically(frames / "empty.png", ""));
  const fs::path out = dir / "out";
  const int rc =
      RunCommand(Tool() + " analyze --jobs 2 -s " + (frames / "settings.json").string() + " -o " +
                     out.string() + " " + frames.string() + " " + (dir / "missing.jpg").string(),
                 &log);
  EXPECT_EQ(rc, 1) << log;
  EXPECT_NE(log.find("corrupt.jpg: cannot decode"), std::string::npos) << log;
  EXPECT_NE(log.find("empty.png: empty file"), std::string::npos) << log;
  EXPECT_NE(log.find("missing.jpg"), std::string::npos) << log;
  EXPECT_NE(log.find("3 of 4 frame(s) failed"), std::string::npos) << log;
  const auto rows = ReadRows(out / "frames.csv");
  ASSERT_EQ(rows.size(), 4u);
  int ok = 0;
  for (const auto& r : rows) ok += r.at("status") == "ok";
  EXPECT_EQ(ok, 1);
}

TEST(RuptureToolTest, BadSettingsAreUsageOrParseErrors) {
  ScratchDir dir;
  std::string log;
  // A value the schema refuses (an unknown key, a value out of range) is a usage error, exit 2;
  // a file that is not JSON a parse error, exit 1 (docs/soilbin-rupture.md).
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "typo.json", R"({"aruco": {"marker_sid_mm": 50}})"));
  EXPECT_EQ(RunCommand(Tool() + " analyze -s " + (dir / "typo.json").string() + " -o " +
                           (dir / "o").string() + " x.jpg",
                       &log),
            2);
  EXPECT_NE(log.find("typo.json:1:12: aruco.marker_sid_mm: unknown key 'marker_sid_mm'"),
            std::string::npos)
      << log;
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "bad.json", R"({"aruco": {"marker_side_mm": -5}})"));
  EXPECT_EQ(RunCommand(Tool() + " analyze -s " + (dir / "bad.json").string() + " -o " +
                           (dir / "o").string() + " x.jpg",
                       &log),
            2);
  EXPECT_NE(log.find("bad.json:1:30: aruco.marker_side_mm: expected a number > 0, found -5"),
            std::string::npos)
      << log;
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "cut.json", R"({"aruco": {"marker_side_mm": )"));
  EXPECT_EQ(RunCommand(Tool() + " analyze -s " + (dir / "cut.json").string() + " -o " +
                           (dir / "o").string() + " x.jpg",
                       &log),
            1);
  EXPECT_NE(log.find("cut.json:1:"), std::string::npos) << log;
  EXPECT_NE(log.find("invalid JSON"), std::string::npos) << log;
  // An ArUco settings file has no scale: --calibration scale must not measure at a made-up one.
  EXPECT_EQ(RunCommand(Tool() + " analyze -s " +
                           soilbin::testing::SampleDataPath("rupture/settings.json").string() +
                           " --calibration scale -o " + (dir / "o").string() + " x.jpg",
                       &log),
            2);
  EXPECT_NE(log.find("--calibration scale needs a scale"), std::string::npos) << log;
}

// The archive path: an ImageJ XY export and the equivalent CSV give the same area.
TEST(RuptureToolTest, ImageJAndCsvBoundariesAgree) {
  ScratchDir dir;
  std::string log;
  const std::string csv = soilbin::testing::TestDataPath("rupture/trapezoid_profile.csv").string();
  const std::string ij = soilbin::testing::TestDataPath("rupture/trapezoid_imagej.txt").string();
  ASSERT_EQ(RunCommand(Tool() + " profile -q -o " + dir.path().string() +
                           " --imagej-mm-per-unit 0.25 " + csv + " " + ij,
                       &log),
            0)
      << log;
  const auto rows = ReadRows(dir / "profiles.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("format"), "csv");
  EXPECT_EQ(rows[1].at("format"), "imagej");
  EXPECT_NEAR(Num(rows[0], "area_mm2"), 6000.0, 1e-3);
  EXPECT_NEAR(Num(rows[1], "area_mm2"), Num(rows[0], "area_mm2"), 1e-3);
  EXPECT_NEAR(Num(rows[1], "width_mm"), 160.0, 1e-3);
  // A flat profile has no rupture: exit 1 and the file named.
  std::string flat = "x_mm,z_mm\n";
  for (int x = -100; x <= 100; x += 5) flat += std::to_string(x) + ",0.0\n";
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "flat.csv", flat));
  EXPECT_EQ(RunCommand(
                Tool() + " profile -o " + (dir / "o2").string() + " " + (dir / "flat.csv").string(),
                &log),
            1);
  EXPECT_NE(log.find("flat.csv: no rupture"), std::string::npos) << log;
}

TEST(RuptureToolTest, VideoGivesItsSharpestFrames) {
  ScratchDir dir;
  std::string log;
  const fs::path video = dir / "pass3.avi";
  ASSERT_EQ(RunCommand(Tool() + " synth -q -o " + (dir / "f").string() +
                           " --count 1 --width 800 --height 533 --video " + video.string(),
                       &log),
            0)
      << log;
  ASSERT_EQ(RunCommand(Tool() + " analyze -q --video-frames 2 --no-overlays -s " +
                           (dir / "f" / "settings.json").string() + " -o " +
                           (dir / "out").string() + " " + video.string(),
                       &log),
            0)
      << log;
  const auto rows = ReadRows(dir / "out" / "frames.csv");
  ASSERT_EQ(rows.size(), 2u);
  // The synthetic video is sharp only at frames 17 and 44.
  EXPECT_EQ(rows[0].at("video_frame"), "17");
  EXPECT_EQ(rows[1].at("video_frame"), "44");
  EXPECT_EQ(rows[0].at("run"), "pass3");
  const auto truth = ReadRows(dir / "f" / "truth.csv");
  EXPECT_LT(std::abs(Num(rows[0], "area_mm2") / Num(truth[0], "true_area_mm2") - 1), 0.02);
  EXPECT_FALSE(fs::exists(dir / "out" / "overlays"));
}

// ChArUco boards: synth writes them through the barrel lens, calibrate-camera --board charuco
// recovers the lens; a wrong board name is a usage error.
TEST(RuptureToolTest, CalibrateCameraFromCharucoFrames) {
  ScratchDir dir;
  const fs::path frames = dir / "ch";
  std::string log;
  ASSERT_EQ(RunCommand(Tool() + " synth -q -o " + frames.string() +
                           " --count 1 --camera-frames 6 --camera-board charuco --width 1200 "
                           "--height 800 --seed 3",
                       &log),
            0)
      << log;
  ASSERT_TRUE(fs::exists(frames / "camera/charuco_01.jpg"));
  const fs::path camera = dir / "camera.json";
  ASSERT_EQ(RunCommand(Tool() + " calibrate-camera --board charuco --square-mm 40 -o " +
                           camera.string() + " " + (frames / "camera").string(),
                       &log),
            0)
      << log;
  EXPECT_NE(log.find("from 6 frames"), std::string::npos) << log;
  auto cam = ReadFileToString(camera);
  ASSERT_TRUE(cam.ok());
  EXPECT_NEAR(nlohmann::json::parse(*cam)["distortion"]["k1"].get<double>(), -0.08, 0.03);
  EXPECT_EQ(RunCommand(Tool() + " calibrate-camera --board circles -o " + camera.string() + " " +
                           (frames / "camera").string(),
                       &log),
            2)
      << log;
  EXPECT_NE(log.find("--board: expected checkerboard or charuco"), std::string::npos) << log;
}

// Issue 23 end to end: synthetic frames with every hard case and checkerboard frames through the
// barrel lens; calibrate-camera writes the lens, the settings name it, and analyze gives every
// frame within 1 % of its truth or flags it with the reason (exit 1 then), never silently off.
TEST(RuptureToolTest, HardCasesWithACalibratedLensAreRightOrFlagged) {
  ScratchDir dir;
  const fs::path frames = dir / "hard";
  const fs::path out = dir / "out";
  std::string log;
  ASSERT_EQ(RunCommand(Tool() + " synth -q -o " + frames.string() +
                           " --count 9 --cases all --camera-frames 6 --width 1200 --height 800 "
                           "--seed 5",
                       &log),
            0)
      << log;
  const fs::path camera = dir / "camera.json";
  ASSERT_EQ(RunCommand(Tool() + " calibrate-camera -o " + camera.string() +
                           " --inner-corners-x 11 --inner-corners-y 7 --square-mm 40 " +
                           (frames / "camera").string(),
                       &log),
            0)
      << log;
  EXPECT_NE(log.find("from 6 frames"), std::string::npos) << log;
  auto cam = ReadFileToString(camera);
  ASSERT_TRUE(cam.ok());
  const auto cam_doc = nlohmann::json::parse(*cam);
  EXPECT_NEAR(cam_doc["distortion"]["k1"].get<double>(), -0.08, 0.03);
  // The settings name the lens file (relative to the settings file).
  auto settings_text = ReadFileToString(frames / "settings.json");
  ASSERT_TRUE(settings_text.ok());
  auto settings = nlohmann::json::parse(*settings_text);
  settings["camera_calibration"] = "../camera.json";
  ASSERT_TRUE(WriteFileAtomically(frames / "settings.json", settings.dump(2)).ok());
  const int rc =
      RunCommand(Tool() + " analyze -q --jobs 2 -s " + (frames / "settings.json").string() +
                     " -o " + out.string() + " " + frames.string(),
                 &log);
  const auto truth = ReadRows(frames / "truth.csv");
  const auto rows = ReadRows(out / "frames.csv");
  ASSERT_EQ(rows.size(), 9u);
  int flagged = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string& st = rows[i].at("status");
    EXPECT_NE(st, "error") << truth[i].at("case") << ": " << rows[i].at("error");
    EXPECT_NE(rows[i].at("camera_calibration").find("camera.json"), std::string::npos);
    if (st == "ok") {
      const double a = Num(rows[i], "area_mm2"), a0 = Num(truth[i], "true_area_mm2");
      EXPECT_LT(std::abs(a / a0 - 1), 0.01) << truth[i].at("case") << ": " << a << " vs " << a0;
    } else if (st == "flagged") {
      ++flagged;
      EXPECT_FALSE(rows[i].at("flags").empty());
      EXPECT_NE(rows[i].at("error").find("frame flagged"), std::string::npos);
    }
  }
  EXPECT_EQ(rc, flagged > 0 ? 1 : 0) << log;
  // The clipped marker is dropped with a note.
  EXPECT_NE(rows[1].at("notes").find("marker 0 dropped"), std::string::npos) << rows[1].at("notes");
  auto schema =
      io::ReadTableSchema(soilbin::testing::SourcePath("data_schema/rupture_frames.schema.json"));
  ASSERT_TRUE(schema.ok());
  auto table = io::ReadCsvFile(out / "frames.csv");
  ASSERT_TRUE(table.ok());
  SOILBIN_EXPECT_OK(io::ValidateTable(*table, *schema));
}

// The README demo: the sample frames give their recorded truth, and every output table matches
// its schema in data_schema/.
TEST(RuptureToolTest, SampleDataMatchesTruthAndSchemas) {
  ScratchDir dir;
  std::string log;
  const fs::path sample = soilbin::testing::SampleDataPath("rupture");
  ASSERT_EQ(RunCommand(Tool() + " analyze -q -s " + (sample / "settings.json").string() + " -o " +
                           (dir / "out").string() + " " + (sample / "pass1").string(),
                       &log),
            0)
      << log;
  const auto truth = ReadRows(sample / "pass1" / "truth.csv");
  const auto rows = ReadRows(dir / "out" / "frames.csv");
  ASSERT_EQ(rows.size(), truth.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_LT(std::abs(Num(rows[i], "area_mm2") / Num(truth[i], "true_area_mm2") - 1), 0.01);
    EXPECT_NEAR(Num(rows[i], "width_mm"), Num(truth[i], "true_width_mm"), 2.0);
    EXPECT_NEAR(Num(rows[i], "depth_mm"), Num(truth[i], "true_depth_mm"), 2.0);
  }
  const std::vector<std::pair<fs::path, std::string>> checks = {
      {dir / "out" / "frames.csv", "rupture_frames.schema.json"},
      {dir / "out" / "runs.csv", "rupture_runs.schema.json"},
      {dir / "out" / "boundaries" / "pass1" / "pass1_001_boundary.csv",
       "rupture_boundary.schema.json"}};
  for (const auto& [csv, schema_name] : checks) {
    auto schema = io::ReadTableSchema(soilbin::testing::SourcePath("data_schema/" + schema_name));
    ASSERT_TRUE(schema.ok()) << schema.status().ToString();
    auto table = io::ReadCsvFile(csv);
    ASSERT_TRUE(table.ok()) << table.status().ToString();
    SOILBIN_EXPECT_OK(io::ValidateTable(*table, *schema));
  }
}

}  // namespace
}  // namespace soilbin
