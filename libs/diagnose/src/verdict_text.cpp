// The verdict in words: FormatVerdictText renders the structured verdict (VerdictStatement) and
// the scores of a Diagnosis as the few sentences the report and the command line print.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "soilbin/diagnose/diagnosis.h"

namespace soilbin::diagnose {
namespace {

std::string Pct(double p) { return fmt::format("{:.1f} %", 100.0 * p); }

std::string Unit(const Candidate& c) { return c.unit.empty() || c.unit == "-" ? "" : " " + c.unit; }

bool Has(const VerdictStatement& st, const char* code) {
  return std::find(st.warnings.begin(), st.warnings.end(), code) != st.warnings.end();
}

// "draft_N +3.1 %, rupture_mm2 −0.4 %".
std::string Changes(const Dataset& ds, const CandidateScore& s) {
  std::vector<std::string> parts;
  for (int o = 0; o < ds.num_outputs() && o < static_cast<int>(s.detectable_change_pct.size()); ++o)
    parts.push_back(fmt::format("{} {:+.1f} %", ds.outputs[o], s.detectable_change_pct[o]));
  return fmt::format("{}", fmt::join(parts, ", "));
}

std::string Detectable(const Dataset& ds, const Diagnosis& d) {
  std::vector<std::string> parts;
  for (std::size_t k = 0; k < d.candidates.size(); ++k) {
    const CandidateScore& s = d.candidates[k];
    const Candidate& c = ds.candidates[k];
    if (!std::isfinite(s.detectable_theta)) {
      parts.push_back(s.detectable_saturated
                          ? fmt::format("{} (not at any strength: the scatter grows with its "
                                        "change, so the gate's power levels off below {:.0f} %)",
                                        s.name, 100.0 * d.options.detect_power)
                      : s.fingerprint_norm > 0.0
                          ? fmt::format("{} (not at any strength: its fingerprint is within its "
                                        "own DEM scatter; rerun it stronger or over paired seeds)",
                                        s.name)
                          : fmt::format("{} (no change at all)", s.name));
      continue;
    }
    parts.push_back(fmt::format("{} {}θ {:.2g} ({} = {:.4g}{}; {})", s.name, s.is_signed ? "±" : "",
                                s.detectable_theta, c.parameter,
                                c.StrengthToValue(s.detectable_theta), Unit(c), Changes(ds, s)));
  }
  for (const auto& s : d.shifts)
    parts.push_back(
        std::isfinite(s.detectable_theta)
            ? fmt::format("a common shift of {} by ±{:.1f} %", ds.outputs[s.shift_output],
                          10.0 * s.detectable_theta)
            : fmt::format("a common shift of {} (not at any size: the bed's offset and the "
                          "scatter, which grows with the shift, hide it)",
                          ds.outputs[s.shift_output]));
  return fmt::format("{}", fmt::join(parts, "; "));
}

std::string NoiseLine(const Dataset& ds, const Diagnosis& d) {
  std::vector<std::string> parts;
  for (int o = 0; o < ds.num_outputs(); ++o) {
    const OutputUncertainty& u = d.uncertainty[o];
    if (u.bed_cv > 0.0 || u.preparation_cv > 0.0)
      parts.push_back(fmt::format(
          "{} τ = {:.1f} %{}", ds.outputs[o], 100.0 * u.bed_cv,
          u.preparation_cv > 0.0 ? fmt::format(", preparation {:.1f} %", 100.0 * u.preparation_cv)
                                 : ""));
  }
  if (parts.empty()) return "";
  return fmt::format("; shared offset of the bed: {}", fmt::join(parts, ", "));
}

std::string Gate(const Dataset& ds, const Diagnosis& d) {
  std::string shifts;
  for (int o = 0; o < ds.num_outputs() && o < static_cast<int>(d.shift_t.size()); ++o)
    shifts += fmt::format("{}{} {:+.2f}", o ? ", " : "", ds.outputs[o], d.shift_t[o]);
  return fmt::format("χ² = {:.1f} over {} cells, common-shift t: {}; gate p = {:.3g}{}", d.chi2_gls,
                     d.cells.size(), shifts, d.gate_p, NoiseLine(ds, d));
}

std::string PatternText(const Dataset& ds, const Diagnosis& d) {
  const ResidualPattern& p = d.pattern;
  std::vector<std::string> parts;
  for (int o = 0; o < ds.num_outputs() && o < static_cast<int>(p.outputs.size()); ++o) {
    const auto& po = p.outputs[o];
    std::string t = fmt::format("{} {:+.2f} SE on average (RMS {:.2f}, {} cell(s) beyond 2 SE)",
                                ds.outputs[o], po.mean_z, po.rms_z, po.beyond_2se);
    for (std::size_t f = 0; f < po.trend_t.size() && f < ds.factors.size(); ++f)
      if (std::abs(po.trend_t[f]) >= 2.0)
        t += fmt::format(", {} with {} (t = {:+.1f})", po.trend_t[f] > 0 ? "growing" : "falling",
                         ds.factors[f], po.trend_t[f]);
    parts.push_back(t);
  }
  std::vector<std::string> worst;
  for (std::size_t j = 0; j < p.worst.size() && j < 3; ++j)
    worst.push_back(fmt::format("{} at {} ({:+.1f} SE)", ds.outputs[p.worst[j].first],
                                ds.conditions[p.worst[j].second].label, p.worst_z[j]));
  return fmt::format(
      "What is left (measured − model, in SE): {}; largest: {}. Check whether this pattern is "
      "physics (add a candidate whose fingerprint has it) or the measurement.",
      fmt::join(parts, "; "), fmt::join(worst, "; "));
}

// The outside-the-list check of the named effect (OutsideListCheck): the warning, its evidence,
// and the catalogue's effects that were not offered on its pair.
std::string OutsideText(const Dataset& ds, const Diagnosis& d) {
  const OutsideListCheck& x = d.statement.outside;
  const Candidate& cand = ds.candidates[x.candidate];
  const CandidateScore& s = d.candidates[x.candidate];
  std::vector<std::string> evidence;
  if (x.ratio_fires) {
    std::vector<std::string> per;
    for (int o = 0; o < ds.num_outputs(); ++o)
      if (std::isfinite(x.se_per_output[o]))
        per.push_back(fmt::format("{} θ = {:.3g} ± {:.2g}", ds.outputs[o], x.theta_per_output[o],
                                  x.se_per_output[o]));
    evidence.push_back(fmt::format(
        "fitted alone, its outputs ask for different strengths ({}; p = {:.3g}), so its "
        "fingerprint's ratio between the outputs is not the data's",
        fmt::join(per, ", "), x.ratio_p));
  }
  const std::string range =
      fmt::format("{:.4g}–{:.4g}{}", std::isfinite(cand.value_min) ? cand.value_min : -INFINITY,
                  std::isfinite(cand.value_max) ? cand.value_max : INFINITY, Unit(cand));
  if (x.interval_beyond_range)
    evidence.push_back(fmt::format(
        "its whole 95 % interval ({:.4g}–{:.4g}{}) lies beyond the catalogue's range of {} ({}): "
        "no {} can be that strong",
        s.value_ci_low, s.value_ci_high, Unit(cand), cand.parameter, range, cand.effect));
  std::string text;
  const std::string others =
      x.unoffered_alike.empty()
          ? std::string("an effect outside the list")
          : fmt::format(
                "an effect outside the list (of the catalogue's not offered on its pair: "
                "{})",
                fmt::join(x.unoffered_alike, ", "));
  if (x.evidence) {
    text += fmt::format(
        " Warning: {} explains the misfit here only as a look-alike: {}. The data point to {} "
        "that moves these outputs like it; run its fingerprint before adopting {}.",
        s.name, fmt::join(evidence, "; "), others, s.name);
  } else if (!x.unoffered_alike.empty()) {
    text += fmt::format(
        " The data cannot tell {} from the catalogue's effects on its pair that were not offered "
        "({}): they are not ruled out; run their fingerprints to rule them out.",
        s.name, fmt::join(x.unoffered_alike, ", "));
  }
  if (x.value_beyond_range && !x.interval_beyond_range)
    text += fmt::format(
        " Its fitted {} ({:.4g}{}) is beyond the catalogue's range ({}): no rerun can be made at "
        "it.",
        cand.parameter, s.value, Unit(cand), range);
  return text;
}

}  // namespace

std::string FormatVerdictText(const Dataset& ds, const Diagnosis& d) {
  const VerdictStatement& st = d.statement;
  std::string text;
  const std::string misses = fmt::format("The baseline misses the measurements ({})", Gate(ds, d));
  switch (d.verdict) {
    case Verdict::kAgrees:
      text = fmt::format(
          "The baseline agrees with the measurements within their uncertainties ({} > {:g}): no "
          "effect is needed, and none is proposed. Effects smaller than these cannot be told from "
          "the model's own scatter here (found at the gate's level with {:.0f} % probability): {}.",
          Gate(ds, d), d.options.gate_alpha, 100.0 * d.options.detect_power, Detectable(ds, d));
      break;
    case Verdict::kNoneExplains:
      text = fmt::format(
          "{}, but no candidate explains the misfit better than 'none' (posterior of none {}). "
          "The model misses something none of the offered candidates explains, or their "
          "fingerprints are too weak (detectable: {}).",
          misses, Pct(d.posterior_none), Detectable(ds, d));
      break;
    case Verdict::kShift: {
      const CandidateScore& s = d.shifts[d.chosen_shift];
      const OutputUncertainty& u = d.uncertainty[s.shift_output];
      text = fmt::format(
          "{}. The misfit is a common shift of {} by {:+.1f} % (± {:.1f} %, posterior {}), "
          "beyond the bed-to-bed scatter (τ = {:.1f} %{}), with no pattern a candidate explains "
          "better: check the overall level (the load cell's calibration, the soil preparation, "
          "the model's calibrated level) before adding physics.",
          misses, ds.outputs[s.shift_output], 100.0 * s.value, 100.0 * s.value_se, Pct(s.posterior),
          100.0 * u.bed_cv,
          u.preparation_cv > 0 ? fmt::format(", preparation {:.1f} %", 100.0 * u.preparation_cv)
                               : "");
      break;
    }
    case Verdict::kRecalibration: {
      const CandidateScore& s = d.candidates[d.chosen];
      const Candidate& c = ds.candidates[d.chosen];
      const double delta = s.value - c.baseline_value;
      text = fmt::format(
          "{}. A mis-set parameter explains it, not a missing effect: {} {} by Δ = {:+.4g}{} "
          "(to {:.4g}{}, 95 % interval {:.4g}–{:.4g}; θ = {:+.3g} ± {:.2g} of the perturbation, "
          "posterior {}, none {}); it removes {} of the misfit.",
          misses,
          d.groups[d.chosen_group].members.size() > 1
              ? fmt::format("recalibrate one of [{}], which these outputs cannot tell apart; the "
                            "strongest is",
                            d.groups[d.chosen_group].name)
              : "recalibrate",
          c.parameter, delta, Unit(c), s.value, Unit(c), s.value_ci_low, s.value_ci_high, s.theta,
          s.theta_se, Pct(d.groups[d.chosen_group].posterior), Pct(d.posterior_none),
          Pct(s.share_explained));
      break;
    }
    case Verdict::kLookAlike:
      text = fmt::format(
          "{}. Look-alikes: [{}] explain the misfit as well as one another{} — a mis-set "
          "parameter, a common shift and a missing effect cannot be told apart on these "
          "outputs. Recalibrate (and check the calibration tests) before adding an effect; "
          "an output or conditions that move them differently would split them.",
          misses, fmt::join(st.named, " | "),
          Has(st, "effect-not-beyond-recalibration")
              ? " (the effect explains nothing that the recalibration does not explain as well)"
              : "");
      break;
    case Verdict::kEffect:
    case Verdict::kGroup: {
      const CandidateScore& s = d.candidates[d.chosen];
      const Candidate& cand = ds.candidates[d.chosen];
      text = fmt::format(
          "{}. {} (posterior {}, none {}): strength θ = {:.3g} ± {:.2g} of the reference, i.e. {} "
          "= {:.4g}{} (95 % interval {:.4g}–{:.4g}); it removes {} of the misfit.",
          misses,
          d.verdict == Verdict::kGroup
              ? fmt::format("The missing effect is one of the group [{}], which these outputs "
                            "cannot tell apart; its strongest member is {}",
                            d.groups[d.chosen_group].name, s.name)
              : fmt::format("The missing effect is most probably {}", s.name),
          Pct(d.verdict == Verdict::kGroup ? d.groups[d.chosen_group].posterior : s.posterior),
          Pct(d.posterior_none), s.theta, s.theta_se, cand.parameter, s.value, Unit(cand),
          s.value_ci_low, s.value_ci_high, Pct(s.share_explained));
      if (s.has_net)
        text += fmt::format(
            " Fitted jointly with the recalibrations (nuisance), θ = {:.3g} ± {:.2g}: it explains "
            "what no recalibration explains as well (p = {:.3g}).",
            s.theta_net, s.theta_net_se, s.p_net);
      break;
    }
  }
  if (d.steps.size() > 1) {
    std::vector<std::string> parts;
    for (std::size_t i = 0; i < d.steps.size(); ++i) {
      const DiagnosisStep& s = d.steps[i];
      std::vector<std::string> th;
      for (std::size_t j = 0; j < s.names.size(); ++j)
        th.push_back(fmt::format(
            "{} θ = {:.3g} ± {}{}", s.names[j], s.theta[j],
            std::isfinite(s.theta_se[j]) ? fmt::format("{:.2g}", s.theta_se[j]) : std::string("∞"),
            j < s.theta_dof.size() && std::isfinite(s.theta_dof[j])
                ? fmt::format(" ({:.0f} dof)", std::max(1.0, s.theta_dof[j]))
                : std::string()));
      parts.push_back(fmt::format("step {}: {} (χ² {:.1f} → {:.1f}, p = {:.3g}; jointly {})", i + 1,
                                  s.name, s.chi2_before, s.chi2_after, s.p_added,
                                  fmt::join(th, ", ")));
    }
    text += fmt::format(" Several explanations, added one after the other: {}.",
                        fmt::join(parts, "; "));
  }
  if (!d.steps.empty()) {
    const DiagnosisStep& last = d.steps.back();
    if (st.misses_something)
      text += fmt::format(
          " The misfit left (χ² = {:.1f}, p = {:.3g}) is still beyond the noise, and no further "
          "candidate explains it: the model misses something none of the offered candidates "
          "explains.",
          last.chi2_after, last.p_left);
    else
      text += fmt::format(" The misfit left (χ² = {:.1f}, p = {:.3g}) is within the noise.",
                          last.chi2_after, last.p_left);
  }
  if (st.misses_something) text += " " + PatternText(ds, d);
  if (st.resolution_limited) {
    std::vector<std::string> parts;
    for (int o = 0; o < ds.num_outputs(); ++o)
      if (d.budget[o].resolution >= 0.0)
        parts.push_back(fmt::format("{} by {:.1f} % against a residual of {:.1f} %", ds.outputs[o],
                                    100.0 * d.budget[o].resolution, 100.0 * d.budget[o].residual));
    text += fmt::format(
        " The second resolution ({}) moves {}: the model is not resolved enough to attribute the "
        "misfit to a physical effect; refine the bin first.",
        ds.resolution_label.empty() ? "baseline_resolution" : ds.resolution_label,
        fmt::join(parts, ", "));
  }
  if (st.outside.checked) text += OutsideText(ds, d);
  if (Has(st, "breaks-calibration"))
    text += fmt::format(
        " It would break the calibration ({}): an explanation of the bin that spoils the "
        "calibration is not an explanation.",
        d.candidates[d.chosen].calibration_note);
  for (std::size_t k = 0; k < d.candidates.size(); ++k)
    if (k != static_cast<std::size_t>(d.chosen) && d.candidates[k].breaks_calibration &&
        std::find(st.named.begin(), st.named.end(), d.candidates[k].name) != st.named.end())
      text += fmt::format(" {} would break the calibration ({}).", d.candidates[k].name,
                          d.candidates[k].calibration_note);
  if (Has(st, "influential-conditions"))
    text += fmt::format(" Leaving out {} condition(s) changes the winner: check them.",
                        d.influential_conditions.size());
  if (Has(st, "partial-confirmation")) {
    int covered = 0;
    for (int i : d.scoring_cells) {
      const ResidualCell& c = d.cells[i];
      if (std::isfinite(ds.confirmation->simulated[c.output][c.condition])) ++covered;
    }
    text += fmt::format(
        " The confirmation rerun covers {} of the {} scored cells (the others failed or were "
        "not run): its χ² compares on those only, and the 'confirmed' stage is over fewer "
        "conditions than the baseline's.",
        covered, d.num_cells);
  }
  if (Has(st, "negative-prediction")) {
    const Grid pred = PredictedSimulation(ds, d.chosen, d.candidates[d.chosen].theta);
    int negative = 0;
    for (int o = 0; o < ds.num_outputs(); ++o)
      for (int c = 0; c < ds.num_conditions(); ++c)
        if (pred[o][c] < 0.0 && ds.baseline[o][c] > 0.0) ++negative;
    text += fmt::format(
        " The linear prediction at θ̂ is negative in {} cell(s), which a draft or an area "
        "cannot be: the response is not linear that far from the runs; trust the rerun, not "
        "the prediction.",
        negative);
  }
  std::vector<std::string> weak;
  for (const auto& s : d.candidates)
    if (s.verdict == "below DEM noise") weak.push_back(s.name);
  if (!weak.empty())
    text += weak.size() == 1
                ? fmt::format(
                      " The fingerprint of {} is no larger than its own DEM noise: rerun it at a "
                      "higher reference strength before ruling it out.",
                      weak[0])
                : fmt::format(
                      " The fingerprints of {} are no larger than their own DEM noise: rerun them "
                      "at a higher reference strength before ruling them out.",
                      fmt::join(weak, ", "));
  if (Has(st, "preparation-unknown"))
    text +=
        " The lab's own preparation-to-preparation offset is unknown (no repeated preparations, "
        "no --preparation-cv) and taken as 0: a shift of the level may be the preparation's.";
  if (d.screening)
    text += fmt::format(" Screening: scored on {} of {} cells.", d.num_cells, d.cells.size());
  if (!d.no_value_cells.empty())
    text += fmt::format(
        " Not scored ({} of {} cells left out): a fingerprint's run gave no value there although "
        "it ran ({}); a rerun gives the same, so only the cells every candidate has are compared.",
        d.cells.size() - d.num_cells, d.cells.size(), fmt::join(d.no_value_cells, "; "));
  return text;
}

}  // namespace soilbin::diagnose
