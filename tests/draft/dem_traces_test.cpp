// Steady draft from DEM traces: a DEM-like trace with a known steady mean, written in each accepted
// format, gives the truth, and the same number as the lab-log routine on the same samples.
#include "soilbin/draft/dem_traces.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "soilbin/core/file_util.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/synth/dewesoft_log.h"
#include "test_util.h"

namespace soilbin::draft {
namespace {

namespace fs = std::filesystem;
using testing::ExpectClose;
using testing::ScratchDir;

struct Trace {
  synth::SimulatedTrace sim;
  std::vector<long long> steps;  // LIGGGHTS steps (uniform traces only).
};

// A tool run at `speed` whose steady draft is `draft` N, sampled every 5 ms (jitter 0: uniform).
synth::SimulatedTrace MakeTrace(double speed, double draft, std::uint64_t seed, double jitter) {
  synth::RunProfile p;
  p.speed_mm_s = speed;
  p.mean_n = {draft, 0.4 * draft, 0.05 * draft};
  p.seed = seed;
  p.pre_roll_s = 0.1;
  auto t = synth::SynthesizeSimulatedTrace(p, 0.005, jitter);
  EXPECT_TRUE(t.ok()) << t.status().ToString();
  return *t;
}

std::string G(double v) { return fmt::format("{:.17g}", v); }

// Fx = -draft (the particles push the tool back), Fy = 0.1 draft, Fz = 0.4 draft.
void WriteTrace(const fs::path& path, TraceFormat format, const synth::SimulatedTrace& t,
                double dt) {
  std::string s;
  const auto& x = t.time_s;
  const auto& f = t.force_n;
  switch (format) {
    case TraceFormat::kPlain:
      s = "# tool force\ntime,Fx,Fy,Fz\n";
      for (std::size_t i = 0; i < x.size(); ++i)
        s += fmt::format("{},{},{},{}\n", G(x[i]), G(-f[i]), G(0.1 * f[i]), G(0.4 * f[i]));
      break;
    case TraceFormat::kEdem:
      s = "\"EDEM Analyst Results Data Export\"\n\"Query:\",\"Tool Total Force\"\n\n"
          "\"Time (s)\",\"Q01: Tool Total Force X (kN)\",\"Q01: Tool Total Force Y (kN)\","
          "\"Q01: Tool Total Force Z (kN)\"\n";
      for (std::size_t i = 0; i < x.size(); ++i)
        s += fmt::format("{},{},{},{}\n", G(x[i]), G(-f[i] / 1000), G(0.1 * f[i] / 1000),
                         G(0.4 * f[i] / 1000));
      break;
    case TraceFormat::kLiggghts:
      s = "# Time-averaged data for fix ftool\n# TimeStep f_tool[1] f_tool[2] f_tool[3]\n";
      for (std::size_t i = 0; i < x.size(); ++i)
        s += fmt::format("{} {} {} {}\n", 30000 + std::llround(x[i] / dt), G(-f[i]), G(0.1 * f[i]),
                         G(0.4 * f[i]));
      break;
    case TraceFormat::kSoilbin:
      s = "time_s,bin.fx_N,bin.fy_N,bin.fz_N,bin.tx_Nm,bin.ty_Nm,bin.tz_Nm,bin.contacts,"
          "shank.fx_N,shank.fy_N,shank.fz_N,shank.tx_Nm,shank.ty_Nm,shank.tz_Nm,shank.contacts\n";
      for (std::size_t i = 0; i < x.size(); ++i)
        s += fmt::format("{},1,2,3,0,0,0,10,{},{},{},0,0,0,42\n", G(x[i]), G(-f[i]), G(0.1 * f[i]),
                         G(0.4 * f[i]));
      break;
  }
  ASSERT_TRUE(WriteFileAtomically(path, s).ok());
}

TEST(DraftDemTracesTest, EveryFormatGivesTheTruthAndTheLabRoutinesNumber) {
  ScratchDir scratch;
  const double dt = 1e-5;
  // Two seeds at each of two conditions; rupture_mm2 is a carried response.
  struct Run {
    double speed, draft;
    std::uint64_t seed;
    TraceFormat format;
  };
  const std::vector<Run> runs = {{350, 110.0, 1, TraceFormat::kPlain},
                                 {350, 110.0, 2, TraceFormat::kEdem},
                                 {450, 90.0, 3, TraceFormat::kLiggghts},
                                 {450, 90.0, 4, TraceFormat::kSoilbin}};
  std::string list =
      "speed_mm_s,depth_mm,file,format,timestep_s,step_origin,draft_column,draft_sign,geometry,"
      "rupture_mm2\n";
  std::vector<synth::SimulatedTrace> traces;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    traces.push_back(MakeTrace(r.speed, r.draft, r.seed, 0.0));
    const std::string file =
        fmt::format("t{}.{}", i, r.format == TraceFormat::kLiggghts ? "txt" : "csv");
    WriteTrace(scratch / file, r.format, traces.back(), dt);
    list += fmt::format("{},150,{},{},{},{},Fx,-1,{},{}\n", r.speed, file, ToString(r.format),
                        r.format == TraceFormat::kLiggghts ? "1e-5" : "",
                        r.format == TraceFormat::kLiggghts ? "30000" : "",
                        r.format == TraceFormat::kSoilbin ? "shank" : "", 4000 + 100 * i);
  }
  SOILBIN_ASSERT_OK(WriteFileAtomically(scratch / "traces.csv", list));
  const auto parsed = ReadTraceList(scratch / "traces.csv");
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  ASSERT_EQ(parsed->entries.size(), 4u);
  DraftOptions options;
  std::vector<TraceRecord> records;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    records.push_back(AnalyzeTrace(parsed->entries[i], options));
    ASSERT_TRUE(records.back().status.ok()) << records.back().status.ToString();
    // The truth: the plateau mean the trace was synthesised with (spikes excluded).
    ExpectClose(records.back().steady.mean, traces[i].truth.steady_mean_n[0], 0.0, 0.01,
                ToString(runs[i].format));
    // The lab routine on the very samples (time and signed draft) gives the same number.
    std::vector<double> time = traces[i].time_s;
    if (runs[i].format == TraceFormat::kLiggghts)  // Whole steps of dt in the file.
      for (double& t : time) t = static_cast<double>(std::llround(t / dt)) * dt;
    const auto direct = FindSteadyDraft(time, traces[i].force_n, options);
    ASSERT_TRUE(direct.ok());
    ExpectClose(records.back().steady.mean, direct->mean, 0.0, 1e-9, "same routine");
  }
  const auto table = io::ParseCsv(SimulationTableCsv(*parsed, records), "sim.csv");
  ASSERT_TRUE(table.ok()) << table.status().ToString();
  ASSERT_EQ(table->num_rows(), 2u);
  EXPECT_EQ(table->header(), (std::vector<std::string>{"speed_mm_s", "depth_mm", "draft_N",
                                                       "draft_N_sd", "draft_N_n", "rupture_mm2"}));
  EXPECT_EQ(table->cell(0, 0), "350");
  EXPECT_EQ(table->cell(0, 4), "2");
  const double mean0 = (records[0].steady.mean + records[1].steady.mean) / 2;
  ExpectClose(table->Number(0, 2).value(), mean0, 1e-9);
  ExpectClose(table->Number(0, 3).value(),
              std::abs(records[0].steady.mean - records[1].steady.mean) / std::sqrt(2.0), 1e-9);
  ExpectClose(table->Number(1, 5).value(), 4250.0, 1e-9);
}

TEST(DraftDemTracesTest, ListErrorsNameTheLineAndColumn) {
  ScratchDir scratch;
  SOILBIN_ASSERT_OK(WriteFileAtomically(scratch / "a.csv",
                                        "speed_mm_s,depth_mm,file,format\n400,150,x.txt,lammps\n"));
  auto r = ReadTraceList(scratch / "a.csv");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("a.csv:2"), std::string::npos) << r.status().ToString();
  EXPECT_NE(r.status().message().find("edem, liggghts, plain or soilbin"), std::string::npos);
  SOILBIN_ASSERT_OK(WriteFileAtomically(
      scratch / "b.csv", "speed_mm_s,depth_mm,file,format\n400,150,x.txt,liggghts\n"));
  r = ReadTraceList(scratch / "b.csv");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("timestep_s"), std::string::npos);
  // Two geometries and none named: the error lists them.
  SOILBIN_ASSERT_OK(WriteFileAtomically(scratch / "f.csv",
                                        "time_s,a.fx_N,a.fy_N,a.fz_N,b.fx_N,b.fy_N,b.fz_N\n"
                                        "0,1,2,3,4,5,6\n"));
  SOILBIN_ASSERT_OK(WriteFileAtomically(
      scratch / "c.csv", "speed_mm_s,depth_mm,file,format\n400,150,f.csv,soilbin\n"));
  const auto list = ReadTraceList(scratch / "c.csv");
  ASSERT_TRUE(list.ok()) << list.status().ToString();
  const auto rec = AnalyzeTrace(list->entries[0], DraftOptions{});
  ASSERT_FALSE(rec.status.ok());
  EXPECT_NE(rec.status.message().find("a, b"), std::string::npos) << rec.status.ToString();
}

TEST(DraftDemTracesTest, ToolWritesTheSimulationTableOfTheSampleTraces) {
  ScratchDir scratch;
  // The bundled sample traces (one condition, three codes) through the command line.
  const fs::path dir = testing::SampleDataPath("dem_traces");
  SOILBIN_ASSERT_OK(WriteFileAtomically(
      scratch / "traces.csv", fmt::format("speed_mm_s,depth_mm,file,format,timestep_s,step_origin\n"
                                          "400,150,{0}/edem_tool_force.csv,edem,,\n"
                                          "400,150,{0}/plain_tool_force.csv,plain,,\n",
                                          dir.string())));
  std::string out;
  const std::string cmd = "'" + testing::BinaryPath("soilbin-draft").string() +
                          "' dem-traces --list '" + (scratch / "traces.csv").string() +
                          "' --out '" + (scratch / "sim.csv").string() + "' --runs-out '" +
                          (scratch / "runs.csv").string() + "' --min-duration-s 0.3";
  ASSERT_EQ(testing::RunCommand(cmd, &out), 0) << out;
  const auto sim = io::ReadCsvFile(scratch / "sim.csv");
  ASSERT_TRUE(sim.ok()) << sim.status().ToString();
  ASSERT_EQ(sim->num_rows(), 1u);
  EXPECT_EQ(sim->cell(0, 4), "2");
  // The EDEM and plain sample files hold the same trace: the SD over the two is 0.
  ExpectClose(sim->Number(0, 3).value(), 0.0, 1e-9);
  EXPECT_GT(sim->Number(0, 2).value(), 10.0);
}

}  // namespace
}  // namespace soilbin::draft
