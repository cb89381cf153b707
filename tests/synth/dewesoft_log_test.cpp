#include "soilbin/synth/dewesoft_log.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "soilbin/core/file_util.h"
#include "soilbin/io/dewesoft.h"
#include "soilbin/signal/steady_state.h"
#include "soilbin/signal/tare.h"
#include "test_util.h"

namespace soilbin::synth {
namespace {

TEST(SynthRunTest, TruthIsTheExactPlateauMeanOfTheSpikeFreeForce) {
  RunProfile p;
  p.spike_rate_hz = 0.0;
  const auto run = SynthesizeRun(p);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  const auto& t = run->truth;
  EXPECT_NEAR(p.MotionDuration(), 1016.0 / 400.0 + 0.225, 1e-12);
  for (int r = 0; r < kNumRoles; ++r) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < run->time_s.size(); ++i) {
      if (run->time_s[i] < t.plateau_start_s || run->time_s[i] > t.plateau_end_s) continue;
      sum += (run->recorded_n[r][i] - p.tare_offset_n[r]) * p.recorded_sign[r];
      ++n;
    }
    EXPECT_NEAR(sum / n, p.mean_n[r], 1e-9) << "role " << r;
  }
  // At rest the recording is the tare offset plus sensor noise.
  EXPECT_NEAR(run->recorded_n[0][10], p.tare_offset_n[0], 5 * p.sensor_noise_n);
  // The same seed gives the same run; another seed does not.
  EXPECT_EQ(SynthesizeRun(p)->recorded_n[0], run->recorded_n[0]);
  p.seed = 2;
  EXPECT_NE(SynthesizeRun(p)->recorded_n[0], run->recorded_n[0]);
}

TEST(SynthRunTest, NoiseHasTheRequestedSize) {
  RunProfile p;
  p.white_noise_fraction = 0.05;
  p.lf_noise_fraction = p.drift_fraction = p.spike_rate_hz = p.sensor_noise_n = 0.0;
  p.stroke_mm = 20000.0;  // A long plateau for a precise SD.
  const auto run = SynthesizeRun(p);
  ASSERT_TRUE(run.ok());
  double ss = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < run->time_s.size(); ++i) {
    if (run->time_s[i] < run->truth.plateau_start_s || run->time_s[i] > run->truth.plateau_end_s)
      continue;
    const double d = run->recorded_n[0][i] - p.tare_offset_n[0] - p.mean_n[0];
    ss += d * d;
    ++n;
  }
  testing::ExpectClose(std::sqrt(ss / n), 5.0, 0.0, 0.05, "white-noise SD");
}

// Every export variant, read back by the io readers and analysed by the signal routine, gives
// the truth within 0.5 % (noise 5.0 % SD, spikes, drift), and every variant gives the same
// number for the same run.
TEST(SynthExportTest, EveryVariantReadsBackToTheTruth) {
  testing::ScratchDir dir;
  for (double speed : {350.0, 450.0}) {
    for (std::uint64_t seed : {21u, 22u}) {
      RunProfile p;
      p.speed_mm_s = speed;
      p.seed = seed;
      p.white_noise_fraction = 0.049;
      p.lf_noise_fraction = 0.01;
      p.mean_n = {36.0 * static_cast<double>(seed - 19), 30.0, 4.0};
      const auto run = SynthesizeRun(p);
      ASSERT_TRUE(run.ok());
      std::optional<double> first;
      for (ExportVariant v : AllExportVariants()) {
        const auto path = dir / (std::string("run_") + ToString(v) + FileExtension(v));
        SOILBIN_ASSERT_OK(WriteExport(*run, v, path));
        const auto log = io::ReadDewesoftFile(path);
        ASSERT_TRUE(log.ok()) << ToString(v) << ": " << log.status().ToString();
        EXPECT_EQ(log->num_samples(), run->time_s.size()) << ToString(v);
        const auto timing = io::CheckTiming(*log, io::TimingOptions{});
        ASSERT_TRUE(timing.ok()) << timing.status().ToString();
        EXPECT_TRUE(timing->issues.empty()) << ToString(v) << ": " << timing->Describe();
        const auto draft = io::ForceInNewtons(*log, {"AI 1/Draft Fx", 1.0, ""});
        ASSERT_TRUE(draft.ok()) << ToString(v) << ": " << draft.status().ToString();
        const auto tare = signal::ComputeTare(log->time_s, *draft, signal::TareOptions{});
        ASSERT_TRUE(tare.ok());
        EXPECT_NEAR(tare->offset, p.tare_offset_n[0], 0.1) << ToString(v);
        const auto tared = signal::ApplyTare(*draft, *tare);
        const auto s = signal::FindSteadyState(log->time_s, tared, signal::SteadyStateOptions{});
        ASSERT_TRUE(s.ok() && s->found) << ToString(v);
        const double rel = s->mean / run->truth.steady_mean_n[0] - 1.0;
        EXPECT_LT(std::abs(rel), 0.005) << ToString(v) << " speed " << speed << " seed " << seed;
        if (!first) first = s->mean;
        // Text exports round to 4 decimals or 15 digits: the variants agree to 0.01 %.
        EXPECT_NEAR(s->mean, *first, 1e-4 * *first) << ToString(v);
        if (v == ExportVariant::kCsvAbsolute || v == ExportVariant::kMat5Datenum) {
          EXPECT_EQ(log->time_base, io::TimeBase::kAbsolute);
          // A datenum in days resolves about 10 us: compare to the millisecond.
          const auto start = io::ParseAbsoluteTime(log->start_time);
          ASSERT_TRUE(start.has_value()) << log->start_time;
          EXPECT_NEAR(static_cast<double>(*start - kDefaultStartMicros), 0.0, 100.0);
        }
      }
    }
  }
}

TEST(SynthExportTest, MatVariablesFollowTheDewesoftNaming) {
  testing::ScratchDir dir;
  const auto run = SynthesizeRun(RunProfile{});
  ASSERT_TRUE(run.ok());
  SOILBIN_ASSERT_OK(WriteExport(*run, ExportVariant::kMat5, dir / "r.mat"));
  const auto log = io::ReadDewesoftMat(dir / "r.mat");
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  ASSERT_EQ(log->channels.size(), 3u);
  EXPECT_EQ(log->channels[0].variable, "Data1_AI_1_Draft_Fx");
  EXPECT_EQ(log->time_header, "Data1_time_AI_1_Draft_Fx");
  EXPECT_EQ(log->Where(5), (dir / "r.mat").string() + ":Data1_time_AI_1_Draft_Fx[5]");
  // Config names with spaces and slashes find the .mat channel.
  EXPECT_TRUE(log->FindChannel("AI 1/Draft Fx").ok());
  EXPECT_TRUE(log->FindChannel("Draft Fx").ok());
  // A configured unit applies (the export has none).
  const auto kn = io::ForceInNewtons(*log, {"AI 1/Draft Fx", 1.0, "kN"});
  ASSERT_TRUE(kn.ok());
  EXPECT_NEAR((*kn)[0], 1000.0 * run->recorded_n[0][0], 1e-9);
}

TEST(SynthExportTest, BrokenMatFilesAreErrors) {
  testing::ScratchDir dir;
  const auto run = SynthesizeRun(RunProfile{});
  SOILBIN_ASSERT_OK(WriteExport(*run, ExportVariant::kMat5, dir / "r.mat"));
  const auto bytes = ReadFileToString(dir / "r.mat");
  ASSERT_TRUE(bytes.ok());
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "cut.mat", bytes->substr(0, 100)));
  const auto cut = io::ReadDewesoftFile(dir / "cut.mat");
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(cut.status().message().find("cut.mat"), std::string::npos) << cut.status().ToString();
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "empty.mat", ""));
  const auto empty = io::ReadDewesoftFile(dir / "empty.mat");
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.status().message().find("empty file, expected a MATLAB MAT-file"),
            std::string::npos);
}

// Each corruption gives an error at the damaged line and column.
TEST(SynthCorruptionTest, ErrorsNameTheDamagedLineAndColumn) {
  const auto run = SynthesizeRun(RunProfile{});
  ASSERT_TRUE(run.ok());
  const auto text = FormatTextExport(*run, ExportVariant::kTxtTab);
  ASSERT_TRUE(text.ok());
  struct Case {
    Corruption c;
    bool at_read;  // The reader fails (else the channel lookup or the timing check).
    std::string what;
  };
  const Case cases[] = {
      {Corruption::kTruncated, true, "the file looks truncated"},
      {Corruption::kTextInCell, true, "expected a number (decimal '.'), found 'n/a'"},
      {Corruption::kMisnamedChannel, false, "closest is column 2 'AI 1/Draft_Fx'"},
      {Corruption::kEmpty, true, "empty file"},
      {Corruption::kUnknownUnit, false, "unknown unit 'kp2', expected a force unit"},
      {Corruption::kHeaderOnly, true, "expected data rows"},
      {Corruption::kDuplicateTime, false, "1 duplicate at"},
      {Corruption::kBackwardsTime, false, "1 backwards at"},
      {Corruption::kGap, false, "1 gap at"},
  };
  for (const auto& c : cases) {
    CorruptionSite site;
    const auto bad = Corrupt(*text, c.c, &site);
    ASSERT_TRUE(bad.ok()) << ToString(c.c);
    const std::string name = std::string("bad_") + ToString(c.c) + ".txt";
    const auto log = io::ParseDewesoftText(*bad, name);
    std::string message;
    if (c.at_read) {
      ASSERT_FALSE(log.ok()) << ToString(c.c);
      message = log.status().message();
    } else {
      ASSERT_TRUE(log.ok()) << ToString(c.c) << ": " << log.status().ToString();
      const auto f = io::ForceInNewtons(*log, {"AI 1/Draft Fx", 1.0, ""});
      if (!f.ok()) {
        message = f.status().message();
      } else {
        const auto timing = io::CheckTiming(*log, io::TimingOptions{});
        ASSERT_TRUE(timing.ok());
        message = timing->Describe();
      }
    }
    const std::string where = site.line == 0 ? name + ":1:1"
                              : site.column == 0
                                  ? fmt::format("{}:{}", name, site.line)
                                  : fmt::format("{}:{}:{}", name, site.line, site.column);
    const std::string where_no_col = fmt::format("{}:{}", name, site.line);
    EXPECT_NE(message.find(c.c == Corruption::kDuplicateTime || c.c == Corruption::kBackwardsTime ||
                                   c.c == Corruption::kGap
                               ? where_no_col
                               : where),
              std::string::npos)
        << ToString(c.c) << ": " << message;
    EXPECT_NE(message.find(c.what), std::string::npos) << ToString(c.c) << ": " << message;
    EXPECT_EQ(CorruptionFromString(ToString(c.c)), c.c);
  }
}

TEST(SynthExportTest, NamesAndProfilesAreChecked) {
  for (auto v : AllExportVariants()) EXPECT_EQ(ExportVariantFromString(ToString(v)), v);
  EXPECT_FALSE(ExportVariantFromString("xlsx").has_value());
  RunProfile p;
  p.stroke_mm = 10.0;
  std::string error;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_NE(error.find("no plateau"), std::string::npos);
  EXPECT_EQ(SynthesizeRun(p).status().code(), StatusCode::kInvalidArgument);
  const auto json = TruthToJson(SynthesizeRun(RunProfile{})->truth, "a.csv", ExportVariant::kCsv);
  EXPECT_NE(json.find("\"steady_mean_n\""), std::string::npos);
}

}  // namespace
}  // namespace soilbin::synth
