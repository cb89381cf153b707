#include "soilbin/signal/steady_state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "soilbin/signal/tare.h"
#include "soilbin/synth/dewesoft_log.h"
#include "test_util.h"

namespace soilbin::signal {
namespace {

// Draft of a synthetic run, tared and signed like the analysis convention.
struct Trace {
  std::vector<double> t, f;
  synth::SynthTruth truth;
};

Trace DraftOf(const synth::RunProfile& p) {
  auto run = synth::SynthesizeRun(p);
  EXPECT_TRUE(run.ok()) << run.status().ToString();
  Trace tr;
  tr.t = run->time_s;
  tr.truth = run->truth;
  const auto tare = ComputeTare(tr.t, run->recorded_n[0], TareOptions{});
  EXPECT_TRUE(tare.ok());
  tr.f = ApplyTare(run->recorded_n[0], *tare);
  for (double& v : tr.f) v *= run->truth.recorded_sign[0];
  return tr;
}

TEST(SteadyStateTest, NoiseFreeTrapezoidGivesTheExactPlateauMean) {
  synth::RunProfile p;
  p.white_noise_fraction = p.lf_noise_fraction = p.drift_fraction = 0.0;
  p.spike_rate_hz = 0.0;
  p.sensor_noise_n = 0.0;
  const Trace tr = DraftOf(p);
  const auto s = FindSteadyState(tr.t, tr.f, SteadyStateOptions{});
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_TRUE(s->found) << s->reason;
  EXPECT_NEAR(s->mean, 100.0, 1e-9);
  EXPECT_NEAR(s->sd, 0.0, 1e-9);
  EXPECT_EQ(s->spikes_total, 0u);
  // The window lies inside the plateau, and covers most of it.
  EXPECT_GE(s->start_s, tr.truth.plateau_start_s - 0.05);
  EXPECT_LE(s->end_s, tr.truth.plateau_end_s + 0.05);
  EXPECT_GT(s->end_s - s->start_s, 0.9 * (tr.truth.plateau_end_s - tr.truth.plateau_start_s));
  EXPECT_DOUBLE_EQ(s->in_band_share, 1.0);
}

// The headline requirement: noise SD up to 5 % of the mean, spikes and drift, within 0.5 %.
TEST(SteadyStateTest, WithinHalfPercentOfTruthOverManySeedsAndSpeeds) {
  double worst = 0.0;
  int runs = 0;
  for (double speed : {350.0, 400.0, 450.0}) {
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
      synth::RunProfile p;
      p.speed_mm_s = speed;
      p.seed = seed;
      p.white_noise_fraction = 0.049;
      p.lf_noise_fraction = 0.01;  // Total sqrt(0.049^2 + 0.01^2) = 5.0 %.
      p.drift_fraction = 0.02;
      p.spike_rate_hz = 1.0;
      p.mean_n[0] = 36.0 + 3.0 * static_cast<double>(seed);
      const Trace tr = DraftOf(p);
      const auto s = FindSteadyState(tr.t, tr.f, SteadyStateOptions{});
      ASSERT_TRUE(s.ok());
      ASSERT_TRUE(s->found) << "seed " << seed << ": " << s->reason;
      const double rel = std::abs(s->mean / tr.truth.steady_mean_n[0] - 1.0);
      worst = std::max(worst, rel);
      EXPECT_LT(rel, 0.005) << "speed " << speed << " seed " << seed << " window " << s->start_s
                            << "-" << s->end_s << " plateau " << tr.truth.plateau_start_s << "-"
                            << tr.truth.plateau_end_s << " spikes " << s->spikes_in_window << "/"
                            << tr.truth.spikes << " dev " << s->max_deviation;
      ++runs;
    }
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
  std::printf("worst relative error over %d runs: %.4f %%\n", runs, 100.0 * worst);
}

TEST(SteadyStateTest, SpikesAreRejectedNotAveraged) {
  synth::RunProfile p;
  p.spike_rate_hz = 4.0;
  p.spike_amplitude_fraction = 0.6;
  p.white_noise_fraction = 0.02;
  p.seed = 7;
  const Trace tr = DraftOf(p);
  ASSERT_GT(tr.truth.spikes, 8);
  SteadyStateOptions with;
  SteadyStateOptions without;
  without.spike_threshold = 0.0;
  const auto a = FindSteadyState(tr.t, tr.f, with);
  const auto b = FindSteadyState(tr.t, tr.f, without);
  ASSERT_TRUE(a.ok() && b.ok() && a->found && b->found);
  EXPECT_LT(std::abs(a->mean / 100.0 - 1.0), 0.005);
  EXPECT_GT(a->spikes_in_window, 5u);
  // Without rejection the spikes bias the mean upwards by roughly their area.
  EXPECT_GT(b->mean, a->mean + 0.5);
}

TEST(SteadyStateTest, FineIrregularSimulatedTraceMatchesTheLog) {
  synth::RunProfile p;
  p.seed = 11;
  auto trace = synth::SynthesizeSimulatedTrace(p, 2e-4, 0.6);  // ~5 kHz, irregular.
  ASSERT_TRUE(trace.ok()) << trace.status().ToString();
  const auto s = FindSteadyState(trace->time_s, trace->force_n, SteadyStateOptions{});
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_TRUE(s->found) << s->reason;
  EXPECT_EQ(s->series.method_used, ResampleMethod::kCellAverage);
  EXPECT_LT(std::abs(s->mean / trace->truth.steady_mean_n[0] - 1.0), 0.005);
  testing::ExpectClose(s->start_s, trace->truth.plateau_start_s, 0.25, 0.0, "window start");
}

TEST(SteadyStateTest, FlatZeroTraceIsFlaggedWithAReason) {
  std::vector<double> t(400), f(400, 0.0);
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = 0.01 * static_cast<double>(i);
  const auto s = FindSteadyState(t, f, SteadyStateOptions{});
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(s->found);
  EXPECT_NE(s->reason.find("never exceeds 0"), std::string::npos) << s->reason;
}

TEST(SteadyStateTest, NoSteadyPartIsFlagged) {
  // A ramp that never levels off: the running average leaves any +/-5 % band within 0.5 s.
  std::vector<double> t(400), f(400);
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = 0.01 * static_cast<double>(i);
    f[i] = 10.0 + 50.0 * t[i];
  }
  const auto s = FindSteadyState(t, f, SteadyStateOptions{});
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(s->found);
  EXPECT_NE(s->reason.find("no window of at least 0.500 s"), std::string::npos) << s->reason;
}

TEST(SteadyStateTest, TiesGoToTheSmallerDeviationThenTheEarlierStart) {
  // Two identical plateaus separated by a dip: equal lengths and deviations, so the earlier one.
  std::vector<double> t(600), f(600, 0.0);
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = 0.01 * static_cast<double>(i);
    if ((i >= 100 && i < 250) || (i >= 350 && i < 500)) f[i] = 50.0;
  }
  SteadyStateOptions options;
  options.running_window_s = 0.05;  // h = 3 (w = 7): m_k = 50 exactly on 150 - 6 samples.
  options.spike_threshold = 0.0;
  const auto s = FindSteadyState(t, f, options);
  ASSERT_TRUE(s.ok());
  ASSERT_TRUE(s->found);
  EXPECT_LT(s->end_s, 2.6);
  EXPECT_EQ(s->window_samples, 144u);
  EXPECT_NEAR(s->mean, 50.0, 1e-9);
  // Make the second plateau flatter around its level: it then wins on deviation.
  for (std::size_t i = 130; i < 220; ++i) f[i] = 50.0 + ((i / 10) % 2 == 0 ? 1.5 : -1.5);
  const auto s2 = FindSteadyState(t, f, options);
  ASSERT_TRUE(s2.ok() && s2->found);
  EXPECT_GT(s2->start_s, 3.4);
  EXPECT_EQ(s2->window_samples, 144u);
  EXPECT_DOUBLE_EQ(s2->max_deviation, 0.0);
}

TEST(SteadyStateTest, ToleranceAndWindowAreHonoured) {
  // A 2 Hz oscillation of +/-9 %: the 0.27 s (27-sample) running average keeps +/-5.3 % of it
  // (box-car gain sin(pi f T) / (pi f T) = 0.585), just outside the band ...
  std::vector<double> t(500), f(500);
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = 0.01 * static_cast<double>(i);
    f[i] = 100.0 * (1.0 + 0.09 * std::sin(2.0 * std::numbers::pi * 2.0 * t[i]));
  }
  SteadyStateOptions narrow;
  narrow.spike_threshold = 0.0;
  narrow.min_duration_s = 1.0;
  const auto a = FindSteadyState(t, f, narrow);
  ASSERT_TRUE(a.ok());
  EXPECT_FALSE(a->found);
  // ... a 0.51 s window (about one period) removes it; a 10 % tolerance accepts the narrow one.
  SteadyStateOptions wide = narrow;
  wide.running_window_s = 0.5;
  const auto b = FindSteadyState(t, f, wide);
  ASSERT_TRUE(b.ok());
  EXPECT_TRUE(b->found) << b->reason;
  SteadyStateOptions loose = narrow;
  loose.tolerance = 0.10;
  const auto c = FindSteadyState(t, f, loose);
  ASSERT_TRUE(c.ok());
  EXPECT_TRUE(c->found) << c->reason;
}

TEST(SteadyStateTest, SecondaryChannelOverTheSameWindow) {
  synth::RunProfile p;
  p.seed = 3;
  auto run = synth::SynthesizeRun(p);
  ASSERT_TRUE(run.ok());
  std::array<std::vector<double>, 3> tared;
  for (int r = 0; r < 3; ++r) {
    const auto tare = ComputeTare(run->time_s, run->recorded_n[r], TareOptions{});
    ASSERT_TRUE(tare.ok());
    tared[r] = ApplyTare(run->recorded_n[r], *tare);
    for (double& v : tared[r]) v *= run->truth.recorded_sign[r];
  }
  const auto s = FindSteadyState(run->time_s, tared[0], SteadyStateOptions{});
  ASSERT_TRUE(s.ok() && s->found);
  const auto v = StatsOverWindow(run->time_s, tared[1], *s, SteadyStateOptions{});
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  EXPECT_LT(std::abs(v->mean / 35.0 - 1.0), 0.01);
  const auto l = StatsOverWindow(run->time_s, tared[2], *s, SteadyStateOptions{});
  ASSERT_TRUE(l.ok());
  EXPECT_NEAR(l->mean, 6.0, 0.1);
}

TEST(SteadyStateTest, BadInputAndOptionsAreErrors) {
  std::vector<double> t = {0.0, 0.01, 0.01, 0.03}, f = {1, 2, 3, 4};
  const auto s = FindSteadyState(t, f, SteadyStateOptions{});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("time[2]"), std::string::npos) << s.status().ToString();
  SteadyStateOptions bad;
  bad.tolerance = 0.0;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("tolerance"), std::string::npos);
  const std::vector<double> t2 = {0.0, 1.0}, f2 = {1.0, 2.0};
  EXPECT_EQ(FindSteadyState(t2, f2, bad).status().code(), StatusCode::kInvalidArgument);
}

TEST(MovingAverageTest, MatchesTheDefinition) {
  const std::vector<double> v = {1, 2, 3, 4, 10};
  const auto m = CenteredMovingAverage(v, 1);
  EXPECT_TRUE(std::isnan(m[0]));
  EXPECT_DOUBLE_EQ(m[1], 2.0);
  EXPECT_DOUBLE_EQ(m[3], 17.0 / 3.0);
  EXPECT_TRUE(std::isnan(m[4]));
  const auto med = RunningMedian(v, 1);
  EXPECT_DOUBLE_EQ(med[3], 4.0);
  EXPECT_DOUBLE_EQ(med[0], 1.5);
}

}  // namespace
}  // namespace soilbin::signal
