// soilbin-session as a program: exit codes, the folder it writes, and its report rendered by a real
// browser (headless Chromium, installed by scripts/setup).
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "soilbin/core/file_util.h"
#include "soilbin/synth/session.h"
#include "test_util.h"

namespace soilbin {
namespace {

namespace fs = std::filesystem;
using testing::BinaryPath;
using testing::RunCommand;
using testing::ScratchDir;

std::string Q(const fs::path& p) { return "'" + p.string() + "'"; }
std::string Session() { return Q(BinaryPath("soilbin-session")); }

fs::path SmallSession(const ScratchDir& scratch) {
  std::vector<synth::ConditionTruth> c = {{400, 150, 78.4, 3.7, 6939.7, 263.1},
                                          {400, 250, 37.5, 4.3, 2216.0, 55.3}};
  synth::SessionSynthOptions o;
  o.replicates = 2;
  o.frame_width_px = 640;
  o.frame_height_px = 480;
  o.session_id = "cli-small";
  const fs::path dir = scratch / "session";
  const auto s = synth::WriteSyntheticSession(dir, c, o);
  EXPECT_TRUE(s.ok()) << s.status().ToString();
  return dir;
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(SessionCliTest, CheckAndUsage) {
  ScratchDir scratch;
  const fs::path dir = SmallSession(scratch);
  std::string out;
  EXPECT_EQ(RunCommand(Session() + " check " + Q(dir), &out), 0) << out;
  EXPECT_NE(out.find("4 run(s)"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(Session() + " process " + Q(dir) + " --bogus", &out), 2) << out;
  EXPECT_EQ(RunCommand(Session() + " frobnicate", &out), 2) << out;
  // A flag of the other subcommand is refused by name.
  EXPECT_EQ(RunCommand(Session() + " check " + Q(dir) + " --jobs 2", &out), 2) << out;
  EXPECT_NE(out.find("--jobs is not a flag of `soilbin-session check` (it belongs to: process)"),
            std::string::npos)
      << out;
  EXPECT_EQ(RunCommand(Session() + " process --help", &out), 0) << out;
  EXPECT_NE(out.find("--jobs"), std::string::npos);
  // A schema violation: exit 1 with the line and the key path.
  std::string yaml = ReadFileToString(dir / "session.yaml").value();
  yaml.replace(yaml.find("speed_mm_s: 400"), 15, "speed_mm_s: fast");
  SOILBIN_ASSERT_OK(WriteFileAtomically(scratch / "bad.yaml", yaml));
  fs::copy(dir / "logs", scratch / "logs");
  EXPECT_EQ(RunCommand(Session() + " check " + Q(scratch / "bad.yaml"), &out), 1) << out;
  EXPECT_TRUE(std::regex_search(out, std::regex(R"(bad\.yaml:\d+:\d+: runs\[0\]\.speed_mm_s)")))
      << out;
}

TEST(SessionCliTest, FailedRunGivesExitOneAfterTheOthers) {
  ScratchDir scratch;
  const fs::path dir = SmallSession(scratch);
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "frames/v400-d150-r1.jpg", "truncated"));
  std::string out;
  EXPECT_EQ(RunCommand(Session() + " process " + Q(dir) + " -o " + Q(scratch / "out") +
                           " --jobs 2 --no-figures --px-per-mm 1",
                       &out),
            1)
      << out;
  EXPECT_NE(out.find("v400-d150-r1.jpg"), std::string::npos) << out;
  EXPECT_NE(out.find("1 failed"), std::string::npos) << out;
  const std::string runs = ReadFileToString(scratch / "out/runs.csv").value();
  EXPECT_EQ(Count(runs, ",ok,"), 3u) << runs;
  EXPECT_EQ(Count(runs, ",failed,"), 1u) << runs;
}

// The report opens in a real browser: headless Chromium renders it and its DOM holds the
// condition and run tables, every figure (inline SVG with drawn paths) and the thumbnails.
// Chromium is a declared dependency (scripts/setup): a missing browser fails the test.
TEST(SessionCliTest, ReportRendersInHeadlessChromium) {
  ScratchDir scratch;
  const fs::path dir = SmallSession(scratch);
  std::string out;
  ASSERT_EQ(RunCommand(Session() + " process " + Q(dir) + " -o " + Q(scratch / "out") +
                           " --jobs 2 --px-per-mm 1",
                       &out),
            0)
      << out;
  ASSERT_TRUE(fs::exists(scratch / "out/report.html"));
  std::string browser;
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    std::string where;
    if (RunCommand(std::string("command -v ") + name, &where) == 0) {
      browser = name;
      break;
    }
  }
  ASSERT_FALSE(browser.empty())
      << "headless Chromium is required for this test: run scripts/setup (Debian package "
         "chromium)";
  std::string dom;
  const std::string cmd = "timeout 120 " + browser +
                          " --headless --no-sandbox --disable-gpu --disable-dev-shm-usage "
                          "--user-data-dir=" +
                          Q(scratch / "profile") + " --dump-dom " +
                          Q("file://" + fs::absolute(scratch / "out/report.html").string()) +
                          " 2>/dev/null";
  ASSERT_EQ(RunCommand(cmd, &dom), 0) << dom.substr(0, 2000);
  EXPECT_NE(dom.find("<title>Soil-bin session cli-small</title>"), std::string::npos);
  // Conditions, runs and inputs; a clean session has no problems table but says so.
  EXPECT_EQ(Count(dom, "<table"), 3u);
  EXPECT_NE(dom.find("No problems"), std::string::npos);
  EXPECT_NE(dom.find("Conditions"), std::string::npos);
  // 4 draft traces and the replicate scatter, each with drawn paths.
  EXPECT_EQ(Count(dom, "<figure>"), 5u);
  EXPECT_GE(Count(dom, "<svg"), 5u);
  EXPECT_GE(Count(dom, "<path"), 20u);
  // One thumbnail per frame, as a JPEG data: URI.
  EXPECT_EQ(Count(dom, "src=\"data:image/jpeg;base64,"), 4u);
  EXPECT_NE(dom.find("v400-d250-r2"), std::string::npos);
}

}  // namespace
}  // namespace soilbin
