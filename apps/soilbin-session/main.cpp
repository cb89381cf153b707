// soilbin-session: a lab session folder in, checked measurements, figures and a report out.
//
//   soilbin-session check SESSION_DIR
//   soilbin-session process SESSION_DIR --out-dir DIR [--jobs N]
//
// docs/soilbin-session.md documents every flag and output; the logic is libs/processing.
#include <fmt/format.h>

#include <functional>
#include <iostream>
#include <thread>

#include "soilbin/cli/cli.h"
#include "soilbin/cli/flags.h"
#include "soilbin/core/logging.h"
#include "soilbin/processing/session_processing.h"

namespace soilbin {
namespace {

namespace fs = std::filesystem;
namespace po = boost::program_options;

constexpr char kTool[] = "soilbin-session";

// Both subcommands' flags, so that a flag of the other one is refused by name.
struct Flags {
  std::string session, out_dir;
  processing::ProcessOptions o;
  bool no_figures = false, no_report = false, no_overlays = false;
};

void Describe(const std::string& command, po::options_description* desc,
              po::positional_options_description* pos, Flags* f) {
  desc->add_options()("session", po::value(&f->session)->required(), "session folder or manifest");
  pos->add("session", 1);
  if (command != "process") return;
  processing::ProcessOptions& o = f->o;
  // clang-format off
  desc->add_options()
      ("out-dir,o", po::value(&f->out_dir)->required(), "output folder (outside the session folder)")
      ("jobs,j", po::value(&o.jobs)->default_value(o.jobs), "runs analysed at once")
      ("processed-at", po::value(&o.processed_at),
       "time recorded in provenance.json (ISO 8601 UTC; default now)")
      ("no-figures", po::bool_switch(&f->no_figures), "skip the gnuplot figures")
      ("no-overlays", po::bool_switch(&f->no_overlays), "skip frame overlays and thumbnails")
      ("no-report", po::bool_switch(&f->no_report), "skip report.html")
      ("steady-tolerance", po::value(&o.steady.tolerance)->default_value(o.steady.tolerance),
       "steady band half-width, fraction of the running average")
      ("steady-min-duration-s",
       po::value(&o.steady.min_duration_s)->default_value(o.steady.min_duration_s),
       "shortest acceptable steady window (s)")
      ("px-per-mm", po::value(&o.px_per_mm)->default_value(o.px_per_mm),
       "rectified frame grid (px per mm)");
  // clang-format on
}

// `soilbin-session COMMAND`: its flags (ParseSubcommand) under its own --help caption.
int SubMain(const std::string& command, const std::string& caption, int argc, char** argv, Flags* f,
            const std::function<Status()>& run) {
  return cli::ParseSubcommand(
      kTool, command, argc, argv, {"check", "process"},
      [&](const std::string& c, po::options_description* d,
          po::positional_options_description* pos) { Describe(c, d, pos, f); },
      run, {.caption = caption, .prefix = ""});
}

int CheckMain(int argc, char** argv) {
  Flags f;
  const std::string& session = f.session;
  return SubMain(
      "check",
      "soilbin-session check SESSION_DIR\n"
      "Validates the session manifest (SESSION_DIR/session.yaml or the manifest file) against\n"
      "data_schema/session_manifest.schema.json and lists its issues (missing files, duplicate\n"
      "run ids, conditions with a single replicate). Exit 1 when the manifest does not load or\n"
      "has errors.\nOptions",
      argc, argv, &f, [&]() -> Status {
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
        if (m.HasErrors())
          return DataError(fmt::format("{}: the manifest has errors", path.string()));
        return Status::Ok();
      });
}

int ProcessMain(int argc, char** argv) {
  Flags f;
  const std::string &session = f.session, &out_dir = f.out_dir;
  processing::ProcessOptions& o = f.o;
  o.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const bool &no_figures = f.no_figures, &no_report = f.no_report, &no_overlays = f.no_overlays;
  const std::string caption(
      "soilbin-session process SESSION_DIR --out-dir DIR [options]\n"
      "Draft extraction and rupture digitising for every run of the session, in parallel; per\n"
      "condition mean, SD and n; runs.csv, conditions.csv, provenance.json, problems.csv,\n"
      "figures/, overlays/ and report.html in DIR (a folder soilbin-archive add accepts). The\n"
      "session folder is never written. Exit 1 when any run failed (after processing the rest).\n"
      "Options");
  bool any_failed = false;
  const int rc = SubMain("process", caption, argc, argv, &f, [&]() -> Status {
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
