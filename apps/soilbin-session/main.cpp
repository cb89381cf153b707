// soilbin-session: a lab session folder in, checked measurements, figures and a report out.
//
//   soilbin-session check SESSION_DIR
//   soilbin-session process SESSION_DIR --out-dir DIR [--jobs N]
//
// docs/soilbin-session.md documents every flag and output; the logic is libs/processing.
#include <fmt/format.h>

#include <iostream>
#include <thread>

#include "soilbin/cli/cli.h"
#include "soilbin/core/logging.h"
#include "soilbin/processing/session_processing.h"

namespace soilbin {
namespace {

namespace fs = std::filesystem;
namespace po = boost::program_options;

constexpr char kTool[] = "soilbin-session";

int CheckMain(int argc, char** argv) {
  std::string session;
  po::options_description desc(
      "soilbin-session check SESSION_DIR\n"
      "Validates the session manifest (SESSION_DIR/session.yaml or the manifest file) against\n"
      "data_schema/session_manifest.schema.json and lists its issues (missing files, duplicate\n"
      "run ids, conditions with a single replicate). Exit 1 when the manifest does not load or\n"
      "has errors.\nOptions");
  desc.add_options()("session", po::value(&session)->required(), "session folder or manifest");
  po::positional_options_description pos;
  pos.add("session", 1);
  return cli::ParseAndRun(std::string(kTool) + " check", argc, argv, desc, &pos, [&]() -> Status {
    session::ManifestLoadOptions lo;
    std::error_code ec;
    const fs::path path =
        fs::is_directory(session, ec) ? fs::path(session) / "session.yaml" : fs::path(session);
    SOILBIN_ASSIGN_OR_RETURN(const session::SessionManifest m,
                             session::LoadSessionManifest(path, lo));
    for (const auto& issue : m.issues) {
      if (issue.severity == session::IssueSeverity::kError)
        LogError("{}", issue.ToString());
      else
        LogWarning("{}", issue.ToString());
    }
    const auto conditions = m.Conditions();
    LogInfo("{}: session {}, {} run(s), {} usable condition(s), {} issue(s)", path.string(),
            m.session.id, m.runs.size(), conditions.size(), m.issues.size());
    if (m.HasErrors()) return DataError(fmt::format("{}: the manifest has errors", path.string()));
    return Status::Ok();
  });
}

int ProcessMain(int argc, char** argv) {
  std::string session, out_dir;
  processing::ProcessOptions o;
  o.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool no_figures = false, no_report = false, no_overlays = false;
  po::options_description desc(
      "soilbin-session process SESSION_DIR --out-dir DIR [options]\n"
      "Draft extraction and rupture digitising for every run of the session, in parallel; per\n"
      "condition mean, SD and n; runs.csv, conditions.csv, provenance.json, problems.csv,\n"
      "figures/, overlays/ and report.html in DIR (a folder soilbin-archive add accepts). The\n"
      "session folder is never written. Exit 1 when any run failed (after processing the rest).\n"
      "Options");
  // clang-format off
  desc.add_options()
      ("session", po::value(&session)->required(), "session folder or manifest")
      ("out-dir,o", po::value(&out_dir)->required(), "output folder (outside the session folder)")
      ("jobs,j", po::value(&o.jobs)->default_value(o.jobs), "runs analysed at once")
      ("processed-at", po::value(&o.processed_at),
       "time recorded in provenance.json (ISO 8601 UTC; default now)")
      ("no-figures", po::bool_switch(&no_figures), "skip the gnuplot figures")
      ("no-overlays", po::bool_switch(&no_overlays), "skip frame overlays and thumbnails")
      ("no-report", po::bool_switch(&no_report), "skip report.html")
      ("steady-tolerance", po::value(&o.steady.tolerance)->default_value(o.steady.tolerance),
       "steady band half-width, fraction of the running average")
      ("steady-min-duration-s",
       po::value(&o.steady.min_duration_s)->default_value(o.steady.min_duration_s),
       "shortest acceptable steady window (s)")
      ("px-per-mm", po::value(&o.px_per_mm)->default_value(o.px_per_mm),
       "rectified frame grid (px per mm)");
  // clang-format on
  po::positional_options_description pos;
  pos.add("session", 1);
  bool any_failed = false;
  const int rc =
      cli::ParseAndRun(std::string(kTool) + " process", argc, argv, desc, &pos, [&]() -> Status {
        o.figures = !no_figures;
        o.report = !no_report;
        o.overlays = !no_overlays;
        SOILBIN_ASSIGN_OR_RETURN(const processing::SessionSummary s,
                                 processing::ProcessSession(session, out_dir, o));
        for (const auto& p : s.problems) {
          const std::string text = (p.where.empty() ? "" : p.where + ": ") +
                                   (p.run_id.empty() ? "" : p.run_id + ": ") + p.message;
          if (p.severity == processing::ProblemSeverity::kError)
            LogError("{}", text);
          else
            LogWarning("{}", text);
        }
        LogInfo("session {}: {} run(s) ok, {} failed, {} excluded; {} condition(s); {:.1f} s",
                s.manifest.session.id, s.ok, s.failed, s.excluded, s.conditions.size(), s.seconds);
        LogInfo("tables in {}/ (runs.csv, conditions.csv, provenance.json, problems.csv)", out_dir);
        if (o.report) LogInfo("report: {}", (fs::path(out_dir) / "report.html").string());
        any_failed = s.failed > 0;
        if (any_failed) return DataError(fmt::format("{} run(s) failed", s.failed));
        return Status::Ok();
      });
  return rc;
}

}  // namespace
}  // namespace soilbin

int main(int argc, char** argv) {
  return soilbin::cli::RunSubcommands(
      soilbin::kTool, argc, argv,
      {{"check", "validate a session manifest and list its issues", soilbin::CheckMain},
       {"process", "process every run, aggregate per condition, write tables, figures, report",
        soilbin::ProcessMain}});
}
