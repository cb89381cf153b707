#include "soilbin/processing/session_report.h"

#include <fmt/format.h>

#include "soilbin/core/file_util.h"
#include "soilbin/core/version.h"
#include "soilbin/report/html_report.h"

namespace soilbin::processing {
namespace {

std::string Fixed(double v, int digits) { return fmt::format("{:.{}f}", v, digits); }

int Digits(const std::string& response) { return response == "rupture_mm2" ? 0 : 1; }

std::string Label(const std::string& response) {
  if (response == "draft_N") return "draft (N)";
  if (response == "vertical_N") return "vertical force (N)";
  if (response == "lateral_N") return "lateral force (N)";
  if (response == "rupture_mm2") return "rupture area (mm²)";
  return response;
}

}  // namespace

std::string RenderSessionReport(const SessionSummary& s, const ProcessOptions& options) {
  const auto& m = s.manifest;
  report::HtmlReport r(fmt::format("Soil-bin session {}", m.session.id));

  r.AddHeading(2, "Session");
  std::vector<std::pair<std::string, std::string>> meta = {
      {"date", m.session.date},
      {"operator", m.session.operator_name},
      {"soil", fmt::format("{}, {} % moisture, {} Mg/m³", m.session.soil.name,
                           m.session.soil.moisture_pct, m.session.soil.bulk_density_mg_m3)},
      {"tool", fmt::format("{} ({}, {} mm wide)", m.session.tool.id, m.session.tool.type,
                           m.session.tool.width_mm)},
      {"runs", fmt::format("{} in the manifest: {} ok, {} failed, {} excluded", m.runs.size(), s.ok,
                           s.failed, s.excluded)},
      {"conditions", std::to_string(s.conditions.size())},
      {"soilbin", VersionString()},
      {"processed at", s.provenance.processed_at},
      {"inputs hashed (SHA-256)", std::to_string(s.provenance.inputs.size())},
      {"processing time", fmt::format("{:.1f} s with {} job(s)", s.seconds, options.jobs)}};
  if (!m.session.location.empty()) meta.insert(meta.begin() + 2, {"location", m.session.location});
  if (!m.session.notes.empty()) meta.insert(meta.begin() + 2, {"notes", m.session.notes});
  r.AddDefinitionList(meta);

  r.AddHeading(2, "Problems");
  int errors = 0;
  for (const auto& p : s.problems) errors += p.severity == ProblemSeverity::kError ? 1 : 0;
  if (s.problems.empty()) {
    r.AddParagraph("No problems: every run was processed and every condition has replicates.");
  } else {
    if (s.failed > 0)
      r.AddNotice(
          fmt::format("{} run(s) failed; they are left out of the condition statistics. "
                      "Fix the inputs and process the session again.",
                      s.failed));
    std::vector<std::vector<report::Cell>> rows;
    for (const auto& p : s.problems)
      rows.push_back({report::Cell(ToString(p.severity),
                                   p.severity == ProblemSeverity::kError ? "bad" : "warn"),
                      p.where, p.run_id, p.message});
    r.AddTable({"severity", "where", "run", "problem"}, rows,
               fmt::format("{} error(s), {} warning(s)", errors,
                           static_cast<int>(s.problems.size()) - errors));
  }

  r.AddHeading(2, "Conditions");
  {
    std::vector<std::string> header = {"#", "speed (mm/s)", "depth (mm)", "runs"};
    for (const auto& resp : s.responses) {
      header.push_back(Label(resp) + " mean");
      header.push_back("SD");
      header.push_back("n");
    }
    std::vector<std::vector<report::Cell>> rows;
    for (std::size_t c = 0; c < s.conditions.size(); ++c) {
      const auto& cond = s.conditions[c];
      std::vector<report::Cell> row = {std::to_string(c + 1), Fixed(cond.speed_mm_s, 0),
                                       Fixed(cond.depth_mm, 0), std::to_string(cond.runs)};
      for (const auto& resp : s.responses) {
        const archive::ResponseStats* st = nullptr;
        for (const auto& x : cond.result.stats)
          if (x.response == resp) st = &x;
        if (!st) {
          row.insert(row.end(), {report::Cell("", "bad"), "", report::Cell("0", "bad")});
          continue;
        }
        row.push_back(Fixed(st->mean, Digits(resp)));
        row.push_back(st->sd ? Fixed(*st->sd, Digits(resp)) : report::Cell("—", "warn"));
        row.push_back(st->n < 2 ? report::Cell(std::to_string(st->n), "warn")
                                : report::Cell(std::to_string(st->n)));
      }
      rows.push_back(std::move(row));
    }
    r.AddTable(header, rows,
               "Per condition: mean, replicate SD (n − 1) and n over the runs with status ok "
               "(conditions.csv)");
    auto svg = ReadFileToString(s.out_dir / "figures/replicates.svg");
    if (svg.ok())
      r.AddSvg(*svg,
               "Replicate scatter: every ok run (points) and the condition mean (bar), conditions "
               "numbered as in the table above.");
  }

  r.AddHeading(2, "Runs");
  {
    std::vector<std::string> header = {"run", "speed (mm/s)", "depth (mm)", "replicate", "status"};
    for (const auto& resp : s.responses) header.push_back(Label(resp));
    header.push_back("note");
    std::vector<std::vector<report::Cell>> rows;
    for (const auto& run : s.runs) {
      const char* cls = run.status == archive::RunStatus::kFailed     ? "bad"
                        : run.status == archive::RunStatus::kExcluded ? "warn"
                                                                      : "good";
      std::vector<report::Cell> row = {run.id, Fixed(run.speed_mm_s, 0), Fixed(run.depth_mm, 0),
                                       std::to_string(run.replicate),
                                       report::Cell(archive::ToString(run.status), cls)};
      for (const auto& resp : s.responses) {
        const std::optional<double> v = resp == "draft_N"      ? run.draft_n
                                        : resp == "vertical_N" ? run.vertical_n
                                        : resp == "lateral_N"  ? run.lateral_n
                                                               : run.rupture_mm2;
        row.push_back(v ? Fixed(*v, Digits(resp)) : "");
      }
      row.push_back(run.note);
      rows.push_back(std::move(row));
    }
    r.AddTable(header, rows, "Every run of the manifest (runs.csv)");
  }

  r.AddHeading(2, "Draft traces");
  r.AddParagraph(
      "Each run's tared draft with its running average, the ±tolerance band and the accepted "
      "steady window (docs/steady-state.md); the steady mean is the run's draft.");
  for (const auto& run : s.runs) {
    if (run.figure_file.empty()) continue;
    auto svg = ReadFileToString(s.out_dir / run.figure_file);
    if (!svg.ok()) continue;
    std::string caption = run.id + ": ";
    if (run.draft && run.draft->status == draft::RunStatus::kOk)
      caption += fmt::format("steady draft {:.2f} N over {:.2f}-{:.2f} s", run.draft->steady.mean,
                             run.draft->steady.start_s, run.draft->steady.end_s);
    else
      caption += "no steady draft (" + run.note + ")";
    r.AddSvg(*svg, caption);
  }

  bool any_thumb = false;
  for (const auto& run : s.runs)
    for (const auto& f : run.frames) any_thumb = any_thumb || !f.thumbnail_jpeg.empty();
  if (any_thumb) {
    r.AddHeading(2, "Rupture frames");
    r.AddParagraph(
        "Overlays of every frame: detected markers, region of interest, extracted profile, fitted "
        "surface and the rupture shaded (full size in overlays/).");
    r.AddRawHtml("<div class=\"thumbs\" style=\"display:flex;flex-wrap:wrap;gap:8px\">");
    for (const auto& run : s.runs) {
      for (const auto& f : run.frames) {
        if (f.thumbnail_jpeg.empty()) continue;
        r.AddRawHtml("<div class=\"thumb\">");
        r.AddImage(f.thumbnail_jpeg, "image/jpeg",
                   f.status.ok() ? fmt::format("{}: {:.0f} mm²", f.file, *f.area_mm2)
                                 : f.file + ": " + f.status.message(),
                   options.thumbnail_width_px);
        r.AddRawHtml(fmt::format(
            "<div style=\"font-size:.8em\">{}</div></div>",
            report::HtmlEscape(f.status.ok() ? fmt::format("{}: {:.0f} mm²", run.id, *f.area_mm2)
                                             : run.id + ": failed")));
      }
    }
    r.AddRawHtml("</div>");
  }

  r.AddHeading(2, "Provenance");
  std::vector<std::pair<std::string, std::string>> prov = {
      {"soilbin version", s.provenance.soilbin_version},
      {"git commit",
       s.provenance.git_commit.empty() ? "(not built from a checkout)" : s.provenance.git_commit},
      {"settings", s.provenance.settings_json}};
  r.AddDefinitionList(prov);
  std::vector<std::vector<report::Cell>> inputs;
  for (const auto& in : s.provenance.inputs) inputs.push_back({in.path, in.sha256});
  r.AddTable({"input", "SHA-256"}, inputs, "Every input file (provenance.json)");
  return r.Render();
}

}  // namespace soilbin::processing
