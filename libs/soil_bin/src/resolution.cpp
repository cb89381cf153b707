// The resolution check: the ladder runs, the level statistics, the Richardson verdict and the
// outputs (resolution.h; docs/resolution.md).
#include "soilbin/soil_bin/resolution.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/numbers.h"
#include "soilbin/core/sha256.h"
#include "soilbin/core/strings.h"
#include "soilbin/figure/figure.h"
#include "soilbin/soil_bin/sweep_file.h"

namespace soilbin::soil_bin {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// (h3^p - h2^p) / (h2^p - h1^p) for h1 < h2 < h3; its limit ln(h3/h2) / ln(h2/h1) at p = 0.
double StepRatio(double h1, double h2, double h3, double p) {
  if (std::fabs(p) < 1e-9) return std::log(h3 / h2) / std::log(h2 / h1);
  const double a = std::pow(h2 / h1, p), b = std::pow(h3 / h1, p);
  return (b - a) / (a - 1.0);
}

// JSON number or null.
json J(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
std::string Cell(double v, int digits = 6) {
  return std::isfinite(v) ? fmt::format("{:.{}g}", v, digits) : std::string();
}

// The record a finished run leaves next to its folder (runs/<tag>.json), so that a study stopped
// part way (an article-size ladder takes hours) resumes: a run whose record carries the same
// fingerprint (the bin at this size and seed, its bed's hash, the condition and the build, as a
// sweep's) is read back instead of run again.
std::string RunFingerprint(const BinSettings& sd, const BedSummary& bed, const Condition& c) {
  return Sha256Hex(fmt::format("{}\nspeed={:.17g}\ndepth={:.17g}", SweepFingerprint(sd, bed, {}),
                               c.speed_mm_s, c.depth_mm));
}

json RunRecord(const ResolutionRun& r, const std::string& fingerprint) {
  return {{"fingerprint", fingerprint},
          {"diameter_m", r.diameter},
          {"seed", r.seed},
          {"particles", r.particles},
          {"steady_found", r.steady_found},
          {"rupture_found", r.rupture_found},
          {"draft_N", J(r.draft_N)},
          {"rupture_mm2", J(r.rupture_mm2)},
          {"rupture_section_sd_mm2", J(r.rupture_section_sd_mm2)},
          {"bulk_density_kg_m3", r.bulk_density},
          {"domain_warnings", r.domain_warnings},
          {"wall_seconds", r.wall_seconds}};
}

// The run recorded at `path` when its fingerprint is `fingerprint`; nothing when there is no
// record, it is another run's, or it cannot be read (then the run is simply done again).
std::optional<ResolutionRun> ReadRunRecord(const fs::path& path, const std::string& fingerprint) {
  if (!fs::exists(path)) return std::nullopt;
  auto text = ReadFileToString(path);
  if (!text.ok()) return std::nullopt;
  try {
    const json j = json::parse(*text);
    if (j.at("fingerprint").get<std::string>() != fingerprint) return std::nullopt;
    auto num = [&](const char* k) { return j.at(k).is_null() ? kNaN : j.at(k).get<double>(); };
    ResolutionRun r;
    r.diameter = j.at("diameter_m").get<double>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.particles = j.at("particles").get<std::size_t>();
    r.steady_found = j.at("steady_found").get<bool>();
    r.rupture_found = j.at("rupture_found").get<bool>();
    r.draft_N = num("draft_N");
    r.rupture_mm2 = num("rupture_mm2");
    r.rupture_section_sd_mm2 = num("rupture_section_sd_mm2");
    r.bulk_density = j.at("bulk_density_kg_m3").get<double>();
    r.domain_warnings = j.at("domain_warnings").get<int>();
    r.wall_seconds = j.at("wall_seconds").get<double>();
    return r;
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

}  // namespace

SeedStats StatsOf(const std::vector<double>& v) {
  SeedStats s;
  double sum = 0;
  for (double x : v) {
    if (std::isfinite(x)) {
      sum += x;
      ++s.n;
    }
  }
  if (s.n == 0) {
    s.mean = s.sd = s.cv = s.se = kNaN;
    return s;
  }
  s.mean = sum / s.n;
  if (s.n < 2) {
    s.sd = s.cv = s.se = kNaN;
    return s;
  }
  double ss = 0;
  for (double x : v) {
    if (std::isfinite(x)) ss += (x - s.mean) * (x - s.mean);
  }
  s.sd = std::sqrt(ss / (s.n - 1));
  s.cv = s.mean != 0 ? s.sd / std::fabs(s.mean) : kNaN;
  s.se = s.sd / std::sqrt(static_cast<double>(s.n));
  return s;
}

const char* ToString(ConvergenceVerdict v) {
  switch (v) {
    case ConvergenceVerdict::kNotJudged:
      return "not_judged";
    case ConvergenceVerdict::kConverged:
      return "converged";
    case ConvergenceVerdict::kNoiseLimited:
      return "noise_limited";
    case ConvergenceVerdict::kNonMonotone:
      return "non_monotone";
    case ConvergenceVerdict::kDiverging:
      return "diverging";
    case ConvergenceVerdict::kNotConverged:
      return "not_converged";
  }
  return "?";
}

Extrapolation ExtrapolateLadder(const std::vector<double>& h, const std::vector<double>& mean,
                                const std::vector<double>& se, double tolerance) {
  Extrapolation x;
  x.order = x.extrapolated = x.finest_error = x.size_for_tolerance = kNaN;
  struct L {
    double h, f, se;
  };
  std::vector<L> lv;
  for (std::size_t i = 0; i < h.size() && i < mean.size(); ++i) {
    if (!(h[i] > 0) || !std::isfinite(mean[i])) continue;
    const double e = i < se.size() && std::isfinite(se[i]) ? se[i] : 0.0;
    lv.push_back({h[i], mean[i], e});
  }
  std::sort(lv.begin(), lv.end(), [](const L& a, const L& b) { return a.h < b.h; });
  for (std::size_t i = 1; i < lv.size(); ++i) {
    if (lv[i].h == lv[i - 1].h) {
      x.reason = "two levels of the same size";
      return x;
    }
  }
  if (lv.size() < 3) {
    x.reason = fmt::format("{} level(s) with a value: three are needed", lv.size());
    return x;
  }
  const L &a = lv[0], &b = lv[1], &c = lv[2];  // Finest first.
  const double e21 = b.f - a.f, e32 = c.f - b.f;
  const double n21 = 2.0 * std::hypot(a.se, b.se), n32 = 2.0 * std::hypot(b.se, c.se);
  if ((n21 > 0 || n32 > 0) && std::fabs(e21) <= n21 && std::fabs(e32) <= n32) {
    const double rel = 2.0 * a.se / std::fabs(a.f);
    x.extrapolated = a.f;
    x.finest_error = rel;
    if (rel <= tolerance) {
      x.verdict = ConvergenceVerdict::kConverged;
      x.converged = true;
      x.size_for_tolerance = c.h;
      x.reason = fmt::format(
          "flat within the seed scatter from {:.4g} to {:.4g} (steps {:.3g}, {:.3g} within 2 SE "
          "{:.3g}, {:.3g}); the finest level's 2 SE is {:.1f} % of its mean",
          c.h, a.h, e32, e21, n32, n21, 100 * rel);
    } else {
      x.verdict = ConvergenceVerdict::kNoiseLimited;
      x.reason = fmt::format(
          "the steps lie within the seed scatter but the finest level's 2 SE is {:.1f} % of its "
          "mean (tolerance {:.1f} %): more seeds or a longer stroke are needed to judge",
          100 * rel, 100 * tolerance);
    }
    return x;
  }
  if (e21 == 0.0) {
    x.verdict = ConvergenceVerdict::kConverged;
    x.converged = true;
    x.extrapolated = a.f;
    x.finest_error = 0.0;
    x.size_for_tolerance = b.h;
    x.reason = "the two finest levels agree exactly";
    return x;
  }
  const double ratio = e32 / e21;
  if (ratio < 0) {
    x.verdict = ConvergenceVerdict::kNonMonotone;
    x.reason = fmt::format(
        "non-monotone ladder (steps {:.4g} then {:.4g} toward the fine end): no order, not "
        "converged",
        e32, e21);
    return x;
  }
  // Solve StepRatio(p) = ratio by bisection (StepRatio increases with p).
  double lo = -8.0, hi = 16.0;
  if (ratio <= StepRatio(a.h, b.h, c.h, lo)) {
    hi = lo;
  } else if (ratio >= StepRatio(a.h, b.h, c.h, hi)) {
    lo = hi;
  } else {
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (StepRatio(a.h, b.h, c.h, mid) < ratio ? lo : hi) = mid;
    }
  }
  const double p = 0.5 * (lo + hi);
  x.order = p;
  if (p <= 1e-6) {
    x.verdict = ConvergenceVerdict::kDiverging;
    x.reason = fmt::format(
        "the steps grow toward the fine end (observed order {:.2f} <= 0): not converged", p);
    return x;
  }
  const double r21p = std::pow(b.h / a.h, p);
  x.extrapolated = a.f + (a.f - b.f) / (r21p - 1.0);
  x.finest_error =
      x.extrapolated != 0 ? std::fabs(a.f - x.extrapolated) / std::fabs(x.extrapolated) : kNaN;
  x.size_for_tolerance =
      x.finest_error > 0 ? a.h * std::pow(tolerance / x.finest_error, 1.0 / p) : c.h;
  x.converged = x.finest_error <= tolerance;
  x.verdict = x.converged ? ConvergenceVerdict::kConverged : ConvergenceVerdict::kNotConverged;
  x.reason = fmt::format(
      "observed order {:.2f}; extrapolated {:.4g}; the finest level ({:.4g}) is {:.1f} % off it "
      "({} {:.1f} %); the tolerance is reached at size {:.3g}{}",
      p, x.extrapolated, a.h, 100 * x.finest_error, x.converged ? "within" : "outside",
      100 * tolerance, x.size_for_tolerance,
      std::fabs(e21) <= n21 || std::fabs(e32) <= n32
          ? " (one step lies within the seed noise: the order and the extrapolation are uncertain)"
          : "");
  return x;
}

bool ResolutionOptions::IsValid(std::string* error) const {
  std::string e;
  std::vector<double> d = diameters;
  std::sort(d.begin(), d.end());
  d.erase(std::unique(d.begin(), d.end()), d.end());
  if (d.size() < 3 || d.size() != diameters.size()) {
    e = "the ladder needs at least three distinct particle diameters";
  } else if (d.front() <= 0) {
    e = "particle diameters must be positive";
  } else if (!(checkpoint_every_s >= 0)) {
    e = "checkpoint_every_s must be >= 0";
  } else if (seeds.empty()) {
    e = "at least one seed";
  } else if (!(tolerance > 0 && tolerance < 1)) {
    e = "the tolerance must be in (0, 1)";
  } else if (!(condition.speed_mm_s > 0 && condition.depth_mm > 0)) {
    e = "speed and depth must be positive";
  } else if (num_threads < 0) {
    e = "threads must be >= 0";
  } else if (!(target_draft_cv > 0 && target_rupture_cv > 0)) {
    e = "the target CVs must be positive";
  }
  std::vector<std::uint64_t> ss = seeds;
  std::sort(ss.begin(), ss.end());
  if (e.empty() && std::adjacent_find(ss.begin(), ss.end()) != ss.end()) e = "a seed twice";
  if (!e.empty() && error) *error = e;
  return e.empty();
}

ResolutionSummary SummarizeRuns(const BinSettings& s, const std::vector<ResolutionRun>& runs,
                                const Condition& c, double tolerance, double target_draft_cv,
                                double target_rupture_cv) {
  ResolutionSummary sum;
  sum.travel = s.travel;
  sum.target_draft_cv = target_draft_cv;
  sum.target_rupture_cv = target_rupture_cv;
  sum.bin = s.name;
  sum.condition = c;
  sum.tool_width = s.shank.thickness;
  sum.tolerance = tolerance;
  sum.runs = runs;
  std::map<double, std::vector<const ResolutionRun*>, std::greater<>> by_d;
  for (const auto& r : runs) by_d[r.diameter].push_back(&r);
  std::vector<double> h, fd, sd, fr, sr;
  for (const auto& [d, rs] : by_d) {
    ResolutionLevel l;
    l.diameter = d;
    l.size_ratio = d / s.shank.thickness;
    l.coarse_graining_factor = s.calibrated_diameter > 0 ? d / s.calibrated_diameter : 1.0;
    std::vector<double> draft, rupture;
    for (const auto* r : rs) {
      draft.push_back(r->steady_found ? r->draft_N : kNaN);
      rupture.push_back(r->rupture_found ? r->rupture_mm2 : kNaN);
      l.particles += static_cast<double>(r->particles) / rs.size();
      l.wall_seconds += r->wall_seconds / rs.size();
    }
    l.draft = StatsOf(draft);
    l.rupture = StatsOf(rupture);
    l.draft_travel_for_target_m = s.travel * std::pow(l.draft.cv / target_draft_cv, 2);
    l.rupture_travel_for_target_m = s.travel * std::pow(l.rupture.cv / target_rupture_cv, 2);
    sum.levels.push_back(l);
    h.push_back(d);
    fd.push_back(l.draft.mean);
    sd.push_back(l.draft.se);
    fr.push_back(l.rupture.mean);
    sr.push_back(l.rupture.se);
  }
  sum.draft = ExtrapolateLadder(h, fd, sd, tolerance);
  sum.rupture = ExtrapolateLadder(h, fr, sr, tolerance);
  return sum;
}

std::string ResolutionSummary::ToString() const {
  std::string t =
      fmt::format("resolution of {} at {:g} mm/s, {:g} mm deep ({} levels, {} runs)", bin,
                  condition.speed_mm_s, condition.depth_mm, levels.size(), runs.size());
  for (const auto& l : levels) {
    t += fmt::format(
        "\n  d {:.1f} mm (d/w {:.3f}, {:.0f} particles): draft {:.4g} N (CV {:.1f} %, n {}), "
        "rupture {:.4g} mm2 (CV {:.1f} %, n {})",
        1e3 * l.diameter, l.size_ratio, l.particles, l.draft.mean, 100 * l.draft.cv, l.draft.n,
        l.rupture.mean, 100 * l.rupture.cv, l.rupture.n);
  }
  t += fmt::format("\n  draft: {}: {}", soil_bin::ToString(draft.verdict), draft.reason);
  t += fmt::format("\n  rupture: {}: {}", soil_bin::ToString(rupture.verdict), rupture.reason);
  return t;
}

namespace {

figure::Panel LadderPanel(const ResolutionSummary& sum, bool draft) {
  figure::Panel p;
  p.title = draft ? "steady draft" : "rupture area (mean over the sections)";
  p.x_label = "particle diameter / tool width d/w";
  p.y_label = draft ? "draft (N)" : "rupture area (mm^2)";
  p.legend_position = "top left";
  figure::Series seeds;
  seeds.label = "seeds";
  seeds.style = figure::SeriesStyle::kPoints;
  seeds.point_size = 0.8;
  seeds.color = "#777777";
  for (const auto& r : sum.runs) {
    const double v =
        draft ? (r.steady_found ? r.draft_N : kNaN) : (r.rupture_found ? r.rupture_mm2 : kNaN);
    if (!std::isfinite(v)) continue;
    seeds.x.push_back(r.diameter / sum.tool_width);
    seeds.y.push_back(v);
  }
  figure::Series mean;
  mean.label = "mean";
  mean.style = figure::SeriesStyle::kLinePoints;
  mean.point_size = 1.2;
  mean.color = "#1f77b4";
  figure::Band band;
  band.label = "mean +/- SD";
  band.color = "#1f77b4";
  for (auto it = sum.levels.rbegin(); it != sum.levels.rend(); ++it) {
    const SeedStats& st = draft ? it->draft : it->rupture;
    mean.x.push_back(it->size_ratio);
    mean.y.push_back(st.mean);
    band.x.push_back(it->size_ratio);
    const double sd = std::isfinite(st.sd) ? st.sd : 0.0;
    band.y_low.push_back(st.mean - sd);
    band.y_high.push_back(st.mean + sd);
  }
  p.bands.push_back(band);
  p.series.push_back(seeds);
  p.series.push_back(mean);
  const Extrapolation& x = draft ? sum.draft : sum.rupture;
  if (std::isfinite(x.extrapolated)) {
    figure::HorizontalLine line;
    line.y = x.extrapolated;
    line.label = fmt::format("extrapolated ({})", soil_bin::ToString(x.verdict));
    line.color = "#d62728";
    p.y_lines.push_back(line);
    figure::HorizontalBand tol;
    tol.y0 = x.extrapolated * (1 - sum.tolerance);
    tol.y1 = x.extrapolated * (1 + sum.tolerance);
    tol.label = fmt::format("+/-{:g} %", 100 * sum.tolerance);
    tol.color = "#d62728";
    tol.opacity = 0.1;
    p.y_bands.push_back(tol);
  }
  if (!sum.levels.empty()) {
    const double lo = sum.levels.back().size_ratio, hi = sum.levels.front().size_ratio;
    p.x_range = std::pair(0.0, hi + 0.1 * (hi - lo) + 1e-9);
  }
  return p;
}

std::string VerdictLine(const char* what, const Extrapolation& x) {
  return fmt::format("- **{}**: {} — {}\n", what, ToString(x.verdict), x.reason);
}

}  // namespace

Status WriteResolutionOutputs(ResolutionSummary* sum, const fs::path& out_dir, bool figure) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return IoError(out_dir.string() + ": cannot create: " + ec.message());
  std::string runs =
      "diameter_mm,seed,particles,steady_found,draft_N,rupture_found,rupture_mm2,"
      "rupture_section_sd_mm2,bulk_density_kg_m3,domain_warnings,wall_s\n";
  for (const auto& r : sum->runs) {
    runs += fmt::format(
        "{:.6g},{},{},{},{},{},{},{},{},{},{:.1f}\n", 1e3 * r.diameter, r.seed, r.particles,
        r.steady_found ? 1 : 0, Cell(r.draft_N), r.rupture_found ? 1 : 0, Cell(r.rupture_mm2),
        Cell(r.rupture_section_sd_mm2), Cell(r.bulk_density), r.domain_warnings, r.wall_seconds);
  }
  std::string levels =
      "diameter_mm,d_over_w,coarse_graining_factor,particles,draft_n,draft_mean_N,draft_sd_N,"
      "draft_cv,draft_se_N,rupture_n,rupture_mean_mm2,rupture_sd_mm2,rupture_cv,rupture_se_mm2,"
      "draft_travel_for_target_cv_m,rupture_travel_for_target_cv_m,wall_s_per_seed\n";
  std::string md = fmt::format(
      "# Resolution of {} at {:g} mm/s, {:g} mm deep\n\n"
      "Tool width w = {:g} mm; travel {:g} mm; tolerance {:g} %; {} runs. The travel for a "
      "target CV assumes the scatter of the steady mean falls as 1/sqrt(travel).\n\n"
      "| d (mm) | d/w | s | particles | draft (N) | SD | CV % | travel for CV {:g} % (m) | "
      "rupture (mm²) | SD | CV % | travel for CV {:g} % (m) | s/seed |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
      sum->bin, sum->condition.speed_mm_s, sum->condition.depth_mm, 1e3 * sum->tool_width,
      1e3 * sum->travel, 100 * sum->tolerance, sum->runs.size(), 100 * sum->target_draft_cv,
      100 * sum->target_rupture_cv);
  for (const auto& l : sum->levels) {
    levels += fmt::format(
        "{:.6g},{:.6g},{:.6g},{:.0f},{},{},{},{},{},{},{},{},{},{},{},{},{:.1f}\n",
        1e3 * l.diameter, l.size_ratio, l.coarse_graining_factor, l.particles, l.draft.n,
        Cell(l.draft.mean), Cell(l.draft.sd), Cell(l.draft.cv), Cell(l.draft.se), l.rupture.n,
        Cell(l.rupture.mean), Cell(l.rupture.sd), Cell(l.rupture.cv), Cell(l.rupture.se),
        Cell(l.draft_travel_for_target_m), Cell(l.rupture_travel_for_target_m), l.wall_seconds);
    md += fmt::format(
        "| {:.3g} | {:.3f} | {:.3g} | {:.0f} | {} | {} | {} | {} | {} | {} | {} | {} | {:.0f} |\n",
        1e3 * l.diameter, l.size_ratio, l.coarse_graining_factor, l.particles,
        Cell(l.draft.mean, 4), Cell(l.draft.sd, 3), Cell(100 * l.draft.cv, 3),
        Cell(l.draft_travel_for_target_m, 3), Cell(l.rupture.mean, 4), Cell(l.rupture.sd, 3),
        Cell(100 * l.rupture.cv, 3), Cell(l.rupture_travel_for_target_m, 3), l.wall_seconds);
  }
  md += "\n" + VerdictLine("steady draft", sum->draft) + VerdictLine("rupture area", sum->rupture);
  auto xj = [](const Extrapolation& x) {
    return json{{"verdict", ToString(x.verdict)},
                {"converged", x.converged},
                {"order", J(x.order)},
                {"extrapolated", J(x.extrapolated)},
                {"finest_error", J(x.finest_error)},
                {"size_for_tolerance_m", J(x.size_for_tolerance)},
                {"reason", x.reason}};
  };
  json lv = json::array();
  for (const auto& l : sum->levels) {
    lv.push_back({{"diameter_m", l.diameter},
                  {"d_over_w", l.size_ratio},
                  {"particles", l.particles},
                  {"draft_mean_N", J(l.draft.mean)},
                  {"draft_cv", J(l.draft.cv)},
                  {"rupture_mean_mm2", J(l.rupture.mean)},
                  {"rupture_cv", J(l.rupture.cv)},
                  {"draft_travel_for_target_cv_m", J(l.draft_travel_for_target_m)},
                  {"rupture_travel_for_target_cv_m", J(l.rupture_travel_for_target_m)}});
  }
  const json j = {{"bin", sum->bin},
                  {"speed_mm_s", sum->condition.speed_mm_s},
                  {"depth_mm", sum->condition.depth_mm},
                  {"tool_width_m", sum->tool_width},
                  {"tolerance", sum->tolerance},
                  {"levels", lv},
                  {"draft", xj(sum->draft)},
                  {"rupture", xj(sum->rupture)}};
  const std::vector<std::pair<std::string, std::string>> files = {
      {"resolution_runs.csv", runs},
      {"resolution.csv", levels},
      {"resolution.md", md},
      {"resolution.json", j.dump(2) + "\n"}};
  for (const auto& [name, text] : files) {
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(out_dir / name, text));
    sum->outputs.push_back(out_dir / name);
  }
  const bool drawable = std::any_of(sum->levels.begin(), sum->levels.end(), [](const auto& l) {
    return std::isfinite(l.draft.mean) || std::isfinite(l.rupture.mean);
  });
  if (figure && drawable) {
    figure::Figure f;
    f.title = fmt::format("resolution ladder: {} at {:g} mm/s, {:g} mm", sum->bin,
                          sum->condition.speed_mm_s, sum->condition.depth_mm);
    // A quantity no level found (a bin too coarse for a cavity) gets no panel: gnuplot cannot
    // draw an empty one.
    for (bool draft : {true, false}) {
      const bool any = std::any_of(sum->levels.begin(), sum->levels.end(), [&](const auto& l) {
        return std::isfinite(draft ? l.draft.mean : l.rupture.mean);
      });
      if (any) {
        f.panels.push_back(LadderPanel(*sum, draft));
      } else {
        f.title += draft ? " (no steady draft at any size)" : " (no rupture at any size)";
      }
    }
    SOILBIN_ASSIGN_OR_RETURN(const auto r, figure::Render(f, out_dir / "resolution"));
    sum->outputs.insert(sum->outputs.end(), r.files.begin(), r.files.end());
  }
  return Status::Ok();
}

Result<ResolutionSummary> RunResolutionStudy(const BinSettings& s, const ResolutionOptions& o,
                                             const fs::path& out_dir, const fs::path& bed_cache) {
  std::string error;
  if (!o.IsValid(&error)) return InvalidArgumentError("resolution: " + error);
  std::vector<double> ds = o.diameters;
  std::sort(ds.begin(), ds.end(), std::greater<>());
  // Every level must be a valid bin (and scale, with coarse graining) before any DEM time.
  for (double d : ds) {
    BinSettings sd = s;
    sd.particle_diameter = d;
    if (!sd.IsValid(&error)) {
      return InvalidArgumentError(
          fmt::format("resolution: {} at d = {:g} mm: {}", s.name, 1e3 * d, error));
    }
  }
  std::vector<ResolutionRun> runs;
  for (double d : ds) {
    for (std::uint64_t seed : o.seeds) {
      BinSettings sd = s;
      sd.particle_diameter = d;
      sd.physics.seed = seed;
      sd.figures = false;
      sd.num_threads = o.num_threads;
      const auto t0 = std::chrono::steady_clock::now();
      const std::string tag = fmt::format("d{:.4g}mm_s{}", 1e3 * d, seed);
      SOILBIN_ASSIGN_OR_RETURN(const BedSummary bed, PrepareBed(sd, bed_cache, o.progress));
      const std::string fingerprint = RunFingerprint(sd, bed, o.condition);
      const fs::path record = out_dir / "runs" / (tag + ".json");
      if (auto done = ReadRunRecord(record, fingerprint)) {
        LogInfo("resolution {}: reused the finished run ({})", tag, record.string());
        runs.push_back(*done);
        continue;
      }
      RunBinOptions ro;
      ro.num_threads = o.num_threads;
      ro.progress = o.progress;
      ro.checkpoint_every_s = o.checkpoint_every_s;
      auto r = RunBin(sd, bed, o.condition, out_dir / "runs" / tag, ro);
      if (!r.ok()) return r.status().WithContext("resolution run " + tag);
      ResolutionRun rr;
      rr.diameter = d;
      rr.seed = seed;
      rr.particles = r->particles;
      rr.steady_found = r->steady_found;
      rr.rupture_found = r->rupture_found;
      rr.draft_N = r->steady_found ? r->draft_N : kNaN;
      rr.rupture_mm2 = r->rupture_found ? r->rupture_mm2 : kNaN;
      rr.rupture_section_sd_mm2 = r->rupture_section_sd_mm2;
      rr.bulk_density = bed.bulk_density;
      rr.domain_warnings = static_cast<int>(r->warnings.size());
      rr.wall_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      LogInfo("resolution {}: {} particles, draft {} N, rupture {} mm2 ({:.0f} s)", tag,
              rr.particles, Cell(rr.draft_N, 4), Cell(rr.rupture_mm2, 4), rr.wall_seconds);
      SOILBIN_RETURN_IF_ERROR(
          WriteFileAtomically(record, RunRecord(rr, fingerprint).dump(2) + "\n"));
      runs.push_back(rr);
    }
  }
  ResolutionSummary sum =
      SummarizeRuns(s, runs, o.condition, o.tolerance, o.target_draft_cv, o.target_rupture_cv);
  SOILBIN_RETURN_IF_ERROR(WriteResolutionOutputs(&sum, out_dir, o.figure));
  return sum;
}

}  // namespace soilbin::soil_bin
