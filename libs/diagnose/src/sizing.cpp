#include "soilbin/diagnose/sizing.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "soilbin/core/file_util.h"
#include "soilbin/core/strings.h"
#include "soilbin/io/csv_table.h"

namespace soilbin::diagnose {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The variance parts of one scoring cell (sizing.h).
struct CellParts {
  int output = 0;
  double lab2 = 0.0;    // L_i²: SE²_meas (at the planned replicates) + s²_ref.
  double ref2 = 0.0;    // s²_ref alone (a reference that is itself one DEM run).
  double within = 0.0;  // s_w,i: one run's independent scatter.
  double bed = 0.0;     // b_i = τ|ŷ|.
  double prep = 0.0;    // p_i = τ_lab|ȳ|.
  double baseline = 0.0;
  double measured = 0.0;  // ȳ_i: the relative parts of L_i grow with it (θ_det below).
  int pilot_runs = 1;     // m of the pilot at this cell.
};

// What a plan gives one fingerprint (or shift) `delta` (per cell, physical units, θ = 1).
struct Prediction {
  double theta = kInf;
  double snr = kInf;
  std::vector<double> change_pct;
};

// m(i) runs averaged at cell i (∞: the DEM parts vanish), F paired fingerprint seeds (∞: exact).
// θ_det is the gate's, as the diagnosis states it (diagnosis.cpp Detectability, GatePower): the
// smallest θ at which the gate of the pilot's diagnosis `d` (its cells, level and shift dof; the
// plan's extra seeds would raise those dof, so this errs large) fires with detect_power, the
// fingerprint taken in the SEs of a session with the effect (L_i grows with ȳ_i + θΔ_i, and so
// does the preparation's loading), the shifts' vectors in the plan's SEs.
Prediction Predict(const Diagnosis& d, const std::vector<CellParts>& cells,
                   const std::vector<double>& delta, int num_outputs,
                   const std::function<double(int)>& runs, double fp_seeds,
                   const DiagnosisOptions& options, bool lab_only = false,
                   double paired_cv = -1.0) {
  std::vector<double> f, a, lab, dem_part, bed_part;
  std::vector<int> out;
  double noise2 = 0.0;
  std::vector<double> noise;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const CellParts& c = cells[i];
    const double m = runs(static_cast<int>(i));
    const double dem = std::isfinite(m) ? c.within * c.within / m : 0.0;
    const double bed = std::isfinite(m) ? c.bed * c.bed / m : 0.0;
    // lab_only: the lab replicates → ∞ too; only a DEM reference's own run stays of L².
    // (1e-9 of L² for the replicates' part: "very many", so that a shift along the preparation's
    // offset keeps its finite floor.)
    const double l2 = lab_only ? c.ref2 + 1e-9 * c.lab2 : c.lab2;
    const double se2 = l2 + dem;
    if (!(se2 > 0.0)) return Prediction{0.0, kInf, std::vector<double>(num_outputs, 0.0)};
    const double se = std::sqrt(se2);
    f.push_back(delta[i] / se);
    a.push_back(std::sqrt(bed + c.prep * c.prep) / se);
    out.push_back(c.output);
    lab.push_back(l2);
    dem_part.push_back(dem);
    bed_part.push_back(bed);
    // One paired difference scatters like two runs, or as the pilot's paired seeds measured.
    const double pair2 = paired_cv >= 0.0 ? paired_cv * paired_cv * c.baseline * c.baseline
                                          : 2.0 * c.within * c.within;
    noise.push_back(std::isfinite(fp_seeds) ? pair2 / (fp_seeds * se2) : 0.0);
  }
  for (double x : WhitenNoise(noise, a, out)) noise2 += x;
  const std::vector<double> wf = Whiten(f, a, out);
  double wn = 0.0;
  for (double x : wf) wn += x * x;
  std::vector<std::vector<double>> wshift;
  for (int o = 0; o < num_outputs; ++o) {
    std::vector<double> g;
    for (std::size_t i = 0; i < cells.size(); ++i)
      g.push_back(cells[i].output == o ? 0.1 * cells[i].baseline / std::sqrt(lab[i] + dem_part[i])
                                       : 0.0);
    wshift.push_back(Whiten(g, a, out));
  }
  const auto wf_at = [&](double theta) {
    std::vector<double> ft(cells.size()), at(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const CellParts& c = cells[i];
      const double grow =
          c.measured != 0.0 ? std::max(0.0, 1.0 + theta * delta[i] / c.measured) : 1.0;
      const double se = std::sqrt(lab[i] * grow * grow + dem_part[i]);
      ft[i] = se > 0.0 ? delta[i] / se : 0.0;
      at[i] = se > 0.0 ? std::sqrt(bed_part[i] + c.prep * c.prep * grow * grow) / se : 0.0;
    }
    return Whiten(ft, at, out);
  };
  Prediction p;
  const double norm = std::sqrt(wn);
  if (!(norm > 0.0)) {
    p.theta = kInf;
  } else {
    const double power = options.detect_power;
    const auto power_at = [&](double theta) { return GatePower(d, wf_at(theta), wshift, theta); };
    double lo = 0.0, hi = 1.0 / norm;
    while (power_at(hi) < power && hi < 1e12 / norm) hi *= 2.0;
    if (power_at(hi) < power) {  // The power levels off below the target (as the diagnosis).
      p.theta = kInf;
    } else {
      for (int it = 0; it < 100 && hi - lo > 1e-4 * hi; ++it) {  // 4 digits, as the diagnosis
        const double mid = 0.5 * (lo + hi);
        (power_at(mid) < power ? lo : hi) = mid;
      }
      p.theta = hi;
    }
  }
  // |W f| against one paired difference's whitened noise over √F, as the diagnosis's "below DEM
  // noise".
  p.snr = noise2 > 0.0 ? std::sqrt(wn / noise2) : kInf;
  // The mean relative change of each output at θ_det (as FitStage's detectable sizes).
  p.change_pct.assign(num_outputs, 0.0);
  std::vector<int> n(num_outputs, 0);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (cells[i].baseline == 0.0) continue;
    p.change_pct[cells[i].output] += 100.0 * p.theta * delta[i] / cells[i].baseline;
    ++n[cells[i].output];
  }
  for (int o = 0; o < num_outputs; ++o) p.change_pct[o] = n[o] > 0 ? p.change_pct[o] / n[o] : 0.0;
  if (!std::isfinite(p.theta)) p.change_pct.assign(num_outputs, kInf);
  return p;
}

std::string Short(double v, int digits = 3) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "";
  return fmt::format("{:.{}g}", v, digits);
}

}  // namespace

bool SizingOptions::IsValid(const Dataset& pilot, std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!diagnosis.IsValid(error)) return false;
  const bool by_change = target_change_percent != 0.0, by_theta = target_theta != 0.0;
  if (by_change && by_theta)
    return fail("give one target: --target-change-percent or --target-theta, not both");
  if (!by_change && !by_theta)
    return fail(
        "no target: give --target-change-percent P (a change of --target-output) or "
        "--target-theta θ (a strength in reference strengths)");
  if (by_change && !(target_change_percent > 0.0 && std::isfinite(target_change_percent)))
    return fail(fmt::format("the target change must be a positive percentage, not {}",
                            target_change_percent));
  if (by_theta && !(target_theta > 0.0 && std::isfinite(target_theta)))
    return fail(fmt::format("the target strength must be positive, not {}", target_theta));
  if (!target_output.empty() &&
      std::find(pilot.outputs.begin(), pilot.outputs.end(), target_output) == pilot.outputs.end())
    return fail(fmt::format("--target-output '{}' is not an output of the manifest ({})",
                            target_output, fmt::join(pilot.outputs, ", ")));
  if (!target_output.empty() && by_theta)
    return fail("--target-output goes with --target-change-percent, not --target-theta");
  if (seeds.empty()) return fail("the list of seeds to size is empty");
  for (int s : seeds)
    if (s < 0) return fail(fmt::format("a number of extra seeds must be ≥ 0, not {}", s));
  if (fingerprint_seeds.empty()) return fail("the list of fingerprint seeds to size is empty");
  for (int f : fingerprint_seeds)
    if (f < 1) return fail(fmt::format("a fingerprint needs at least 1 seed, not {}", f));
  if (lab_replicates < 0) return fail("the lab replicates must be ≥ 0 (0: the pilot's)");
  if (!(min_fingerprint_snr >= 0.0)) return fail("the fingerprint SNR must be ≥ 0");
  if (!(seconds_per_condition >= 0.0) || !std::isfinite(seconds_per_condition))
    return fail("the seconds per condition must be ≥ 0");
  for (const auto& n : candidates)
    if (pilot.CandidateIndex(n) < 0)
      return fail(fmt::format("--candidates names '{}', which has no fingerprint table", n));
  return true;
}

Result<Sizing> SizeDiagnosis(const Dataset& pilot_in, const SizingOptions& options) {
  std::string error;
  if (!options.IsValid(pilot_in, &error)) return InvalidArgumentError(error);
  if (pilot_in.baseline_seeds.empty())
    return DataError(
        "the pilot has no extra baseline seed ('baseline_seeds'): the DEM's within-bed scatter and "
        "the bed-to-bed offset cannot be told apart without at least one; run one "
        "(soilbin-diagnose plan --seeds 1) before sizing");
  Dataset pilot = pilot_in;
  if (!options.candidates.empty()) {
    std::vector<Candidate> kept;
    for (const auto& c : pilot.candidates)
      if (std::find(options.candidates.begin(), options.candidates.end(), c.name) !=
          options.candidates.end())
        kept.push_back(c);
    pilot.candidates = std::move(kept);
  }
  // The pilot as the averaged diagnosis sees it: the uncertainty stage gives the parts.
  const Dataset avg = AverageBaselineSeeds(pilot);
  Diagnosis d;
  d.options = options.diagnosis;
  d.options.fingerprint_correlation = 1.0;
  SOILBIN_RETURN_IF_ERROR(UncertaintyStage(avg, &d));
  if (d.num_cells < 2)
    return DataError(
        fmt::format("only {} cell(s) are covered by every fingerprint table", d.num_cells));

  Sizing s;
  s.options = options;
  s.pilot_seeds = static_cast<int>(pilot.baseline_seeds.size());
  s.conditions = pilot.num_conditions();
  s.pilot_fingerprint_seeds = 0;
  for (const auto& c : pilot.candidates)
    s.pilot_fingerprint_seeds = s.pilot_fingerprint_seeds == 0
                                    ? c.fingerprint_seeds
                                    : std::min(s.pilot_fingerprint_seeds, c.fingerprint_seeds);
  if (s.pilot_fingerprint_seeds == 0) s.pilot_fingerprint_seeds = 1;
  s.target_output = 0;
  if (!options.target_output.empty())
    s.target_output = static_cast<int>(
        std::find(pilot.outputs.begin(), pilot.outputs.end(), options.target_output) -
        pilot.outputs.begin());
  const int no = pilot.num_outputs();

  std::vector<CellParts> cells;
  double lab_sum = 0.0;
  int lab_n = 0;
  for (int i : d.scoring_cells) {
    const ResidualCell& rc = d.cells[i];
    const OutputUncertainty& u = d.uncertainty[rc.output];
    CellParts c;
    c.output = rc.output;
    c.baseline = rc.baseline;
    c.pilot_runs = std::max(1, u.runs_averaged[rc.condition]);
    const int n = pilot.measured_n[rc.output][rc.condition];
    const double rep =
        options.lab_replicates > 0 ? static_cast<double>(n) / options.lab_replicates : 1.0;
    const double sm = u.se_measured[rc.condition], sr = u.s_reference[rc.condition];
    c.lab2 = sm * sm * rep + sr * sr;
    c.ref2 = sr * sr;
    c.within = u.s_dem[rc.condition] * std::sqrt(static_cast<double>(c.pilot_runs));
    c.bed = u.bed_cv * std::abs(rc.baseline);
    c.prep = u.preparation_cv * std::abs(rc.measured);
    c.measured = rc.measured;
    if (rc.output == s.target_output && rc.measured != 0.0) {
      lab_sum += c.lab2 / (rc.measured * rc.measured);
      ++lab_n;
    }
    cells.push_back(c);
  }
  const OutputUncertainty& ut = d.uncertainty[s.target_output];
  s.lab_cv = lab_n > 0 ? std::sqrt(lab_sum / lab_n) : 0.0;
  s.within_cv = ut.bed_dof > 0 ? ut.within_dem_cv : ut.dem_cv;
  s.bed_cv = ut.bed_cv;
  s.preparation_cv = ut.preparation_cv;
  s.preparation_source = ut.preparation_source;

  // The items sized: every candidate, then (for a change target) the target output's shift.
  struct Item {
    std::string name, kind;
    std::vector<double> delta;
    bool is_shift = false;
    int fp_seeds = 1;
    double paired_cv = -1.0;  // Candidate::paired_noise_cv.
  };
  std::vector<Item> items;
  for (const auto& cand : avg.candidates) {
    Item it;
    it.name = cand.name;
    it.kind = ToString(cand.kind);
    it.fp_seeds = cand.fingerprint_seeds;
    it.paired_cv = cand.paired_noise_cv;
    for (int i : d.scoring_cells) {
      const ResidualCell& rc = d.cells[i];
      it.delta.push_back(cand.simulated[rc.output][rc.condition] - rc.baseline);
    }
    items.push_back(std::move(it));
  }
  const bool by_change = options.target_change_percent > 0.0;
  if (by_change) {
    Item it;
    it.name = "shift:" + pilot.outputs[s.target_output];
    it.kind = "shift";
    it.is_shift = true;
    for (int i : d.scoring_cells) {
      const ResidualCell& rc = d.cells[i];
      it.delta.push_back(rc.output == s.target_output ? 0.1 * rc.baseline : 0.0);
    }
    items.push_back(std::move(it));
  }
  const int K = static_cast<int>(avg.candidates.size());
  const std::function<double(int)> pilot_runs = [&](int i) { return cells[i].pilot_runs; };
  const std::function<double(int)> infinite_runs = [](int) { return kInf; };

  for (const Item& it : items) {
    CandidateSizing cs;
    cs.name = it.name;
    cs.kind = it.kind;
    const Prediction unit =
        Predict(d, cells, it.delta, no, pilot_runs, it.fp_seeds, d.options, false, it.paired_cv);
    cs.pilot_theta = unit.theta;
    cs.pilot_snr = it.is_shift ? kInf : unit.snr;
    // The change of the target output at θ = 1.
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (cells[i].output == s.target_output && cells[i].baseline != 0.0) {
        sum += 100.0 * it.delta[i] / cells[i].baseline;
        ++n;
      }
    cs.change_per_theta_pct = n > 0 ? sum / n : 0.0;
    if (by_change) {
      cs.target_theta = cs.change_per_theta_pct != 0.0
                            ? options.target_change_percent / std::abs(cs.change_per_theta_pct)
                            : kInf;
    } else {
      cs.target_theta = options.target_theta;
    }
    cs.floor_theta = Predict(d, cells, it.delta, no, infinite_runs, kInf, d.options).theta;
    cs.floor_theta_lab_only =
        Predict(d, cells, it.delta, no, infinite_runs, kInf, d.options, true).theta;
    cs.reachable = std::isfinite(cs.target_theta) && cs.floor_theta <= cs.target_theta;
    s.candidates.push_back(std::move(cs));
  }
  // The floor's dominant part on the target output: the measurement, the reference's own DEM run
  // (a synthetic session) or the lab preparation.
  {
    double meas = 0.0, ref = 0.0;
    int n = 0;
    for (int i : d.scoring_cells) {
      const ResidualCell& rc = d.cells[i];
      if (rc.output != s.target_output || rc.measured == 0.0) continue;
      const OutputUncertainty& u = d.uncertainty[rc.output];
      const int nr = pilot.measured_n[rc.output][rc.condition];
      const double rep =
          options.lab_replicates > 0 ? static_cast<double>(nr) / options.lab_replicates : 1.0;
      meas += u.se_measured[rc.condition] * u.se_measured[rc.condition] * rep /
              (rc.measured * rc.measured);
      ref +=
          u.s_reference[rc.condition] * u.s_reference[rc.condition] / (rc.measured * rc.measured);
      ++n;
    }
    meas = n > 0 ? std::sqrt(meas / n) : 0.0;
    ref = n > 0 ? std::sqrt(ref / n) : 0.0;
    std::string part;
    if (s.preparation_cv >= meas && s.preparation_cv >= ref && s.preparation_cv > 0.0)
      part = fmt::format("the lab preparation's shared offset (CV {:.1f} %, {})",
                         100.0 * s.preparation_cv, s.preparation_source);
    else if (ref >= meas)
      part =
          fmt::format("the reference's own DEM run (scatter {:.1f} % per condition)", 100.0 * ref);
    else
      part = fmt::format("the lab's measurement noise (SE {:.1f} % of the mean per condition)",
                         100.0 * meas);
    for (auto& cs : s.candidates) cs.floor_part = part;
  }

  // The plans.
  const int N = s.conditions;
  for (int S : options.seeds)
    for (int F : options.fingerprint_seeds) {
      if (F > 1 + S) continue;  // A fingerprint seed pairs with a baseline seed.
      const RunBudget b = ComputeRunBudget(N, S, K, 0, -1, F);
      const std::function<double(int)> plan_runs = [S](int) { return 1.0 + S; };
      for (std::size_t k = 0; k < items.size(); ++k) {
        const Item& it = items[k];
        if (it.is_shift && F != options.fingerprint_seeds.front()) continue;
        const Prediction p =
            Predict(d, cells, it.delta, no, plan_runs, F, d.options, false, it.paired_cv);
        SizingRow row;
        row.name = it.name;
        row.kind = it.kind;
        row.seeds = S;
        row.fingerprint_seeds = it.is_shift ? 0 : F;
        row.runs_averaged = 1 + S;
        row.detectable_theta = p.theta;
        row.detectable_change_pct = p.change_pct;
        row.fingerprint_snr = it.is_shift ? kInf : p.snr;
        row.meets = p.theta <= s.candidates[k].target_theta &&
                    (it.is_shift || options.min_fingerprint_snr == 0.0 ||
                     p.snr > options.min_fingerprint_snr);  // ≤ 1: "below DEM noise".
        const RunBudget rb = it.is_shift ? ComputeRunBudget(N, S, K, 0, -1, 1) : b;
        row.dem_runs = rb.total;
        row.cpu_s =
            options.seconds_per_condition > 0.0 ? rb.total * options.seconds_per_condition : -1.0;
        const int idx = static_cast<int>(s.rows.size());
        s.rows.push_back(row);
        int& best = s.candidates[k].smallest_plan;
        if (row.meets &&
            (best < 0 || row.dem_runs < s.rows[best].dem_runs ||
             (row.dem_runs == s.rows[best].dem_runs && row.seeds < s.rows[best].seeds)))
          best = idx;
      }
    }
  // The plan for all: the most items met, then the fewest runs, then the fewest seeds.
  int best_met = -1, best_runs = 0, best_s = 0;
  for (int S : options.seeds)
    for (int F : options.fingerprint_seeds) {
      if (F > 1 + S) continue;
      int met = 0;
      for (const auto& row : s.rows) {
        const bool same = row.seeds == S && (row.kind == "shift" || row.fingerprint_seeds == F);
        if (same && row.meets) ++met;
      }
      const int runs = ComputeRunBudget(N, S, K, 0, -1, F).total;
      if (met > best_met ||
          (met == best_met && (runs < best_runs || (runs == best_runs && S < best_s)))) {
        best_met = met;
        best_runs = runs;
        best_s = S;
        s.chosen_seeds = S;
        s.chosen_fingerprint_seeds = F;
      }
    }
  s.meets_all = best_met == static_cast<int>(items.size());
  if (s.chosen_seeds >= 0)
    s.budget = ComputeRunBudget(N, s.chosen_seeds, K, 0, -1, s.chosen_fingerprint_seeds);

  // What the numbers do not show.
  s.notes.push_back(fmt::format(
      "the sizes are those of `analyze --average-seeds` (the baseline averaged over its 1 + S "
      "runs, each fingerprint over F paired seeds); the bed's τ comes from {} degree(s) of "
      "freedom, the fingerprints' changes from the pilot's own runs, so the predictions are as "
      "uncertain as those estimates",
      ut.bed_dof));
  {
    std::vector<std::string> measured, assumed;
    for (const auto& c : avg.candidates)
      (c.paired_noise_cv >= 0.0 ? measured : assumed)
          .push_back(c.paired_noise_cv >= 0.0
                         ? fmt::format("{} {:.1f} %", c.name, 100.0 * c.paired_noise_cv)
                         : c.name);
    if (!measured.empty())
      s.notes.push_back(fmt::format(
          "the scatter of one paired fingerprint difference is measured from the pilot's paired "
          "seeds for {}",
          fmt::join(measured, ", ")));
    if (!assumed.empty())
      s.notes.push_back(fmt::format(
          "the fingerprints' own noise ({}) is taken as two independent runs' (2σ_w², what the "
          "reduced bins show); run them on paired seeds (plan --fingerprint-seeds 2, the "
          "manifest's seed_tables) to measure it",
          fmt::join(assumed, ", ")));
  }
  if (d.screening)
    s.notes.push_back(fmt::format(
        "the fingerprints cover {} of the {} cells (a screening pilot): the sizes are for those "
        "cells; completed fingerprints cover more and see smaller effects",
        d.num_cells, static_cast<int>(d.cells.size())));
  if (s.preparation_source == "unknown")
    s.notes.push_back(
        "the lab preparation's offset is unknown (taken as 0: no lab_preparations, no "
        "--preparation-cv): the floor that no DEM work can lower may be higher than shown");
  if (options.seconds_per_condition <= 0.0)
    s.notes.push_back(
        "the pilot's tables carry no run times: give --seconds-per-condition for the CPU time");
  return s;
}

std::string FormatSizingText(const Dataset& pilot, const Sizing& s) {
  const std::string out = pilot.outputs[s.target_output];
  std::string t = fmt::format(
      "Pilot: {} extra seed(s), fingerprints on {} seed(s); on {} the lab's part is {:.1f} %, one "
      "DEM run's scatter {:.1f} %, the bed's offset {:.1f} % ({} dof), the preparation's {:.1f} % "
      "({}).\n",
      s.pilot_seeds, s.pilot_fingerprint_seeds, out, 100.0 * s.lab_cv, 100.0 * s.within_cv,
      100.0 * s.bed_cv, s.pilot_seeds, 100.0 * s.preparation_cv, s.preparation_source);
  const bool by_change = s.options.target_change_percent > 0.0;
  t += by_change ? fmt::format("Target: a change of {} by {:g} % (power {:g} at α = {:g}).\n", out,
                               s.options.target_change_percent, s.options.diagnosis.detect_power,
                               s.options.diagnosis.gate_alpha)
                 : fmt::format("Target: a strength θ = {:g} (power {:g} at α = {:g}).\n",
                               s.options.target_theta, s.options.diagnosis.detect_power,
                               s.options.diagnosis.gate_alpha);
  for (const auto& c : s.candidates) {
    t += fmt::format("  {}: θ_T = {}; θ_det now {} (S/N {}), floor {} ", c.name,
                     Short(c.target_theta), Short(c.pilot_theta), Short(c.pilot_snr, 2),
                     Short(c.floor_theta));
    if (!std::isfinite(c.target_theta)) {
      t += fmt::format("— it does not move {}\n", out);
    } else if (!c.reachable) {
      t += fmt::format("— unreachable by DEM work alone: {} sets the floor", c.floor_part);
      t += c.floor_theta_lab_only <= c.target_theta
               ? "; more lab replicates would lower it\n"
               : "; more lab replicates would not suffice (repeated preparations would)\n";
    } else if (c.smallest_plan >= 0) {
      const SizingRow& r = s.rows[c.smallest_plan];
      t += fmt::format("— met with S = {}{} ({} runs)\n", r.seeds,
                       r.kind == "shift" ? "" : fmt::format(", F = {}", r.fingerprint_seeds),
                       r.dem_runs);
    } else {
      // Met in θ somewhere, but not with the fingerprint above its noise?
      double best_snr = 0.0;
      bool theta_ok = false;
      for (const auto& r : s.rows)
        if (r.name == c.name && r.detectable_theta <= c.target_theta) {
          theta_ok = true;
          best_snr = std::max(best_snr, r.fingerprint_snr);
        }
      if (theta_ok)
        t += fmt::format(
            "— its fingerprint stays below S/N {:g} (at most {}) within the seeds tried: run it on "
            "more paired seeds (S/N grows like √F) or at a higher reference strength (S/N grows "
            "with it)\n",
            s.options.min_fingerprint_snr, Short(best_snr, 2));
      else
        t += "— not met within the seeds tried (try more)\n";
    }
  }
  if (s.chosen_seeds >= 0) {
    t += fmt::format("{}: S = {} extra seed(s), F = {} seed(s) per fingerprint.\n",
                     s.meets_all ? "Smallest plan meeting the target"
                                 : "No plan tried meets the target for all; the closest",
                     s.chosen_seeds, s.chosen_fingerprint_seeds);
    t += s.budget.ToText();
    if (s.options.seconds_per_condition > 0.0)
      t += fmt::format("  CPU time            {:.0f} s ({:.1f} h at {:g} s per condition)\n",
                       s.budget.total * s.options.seconds_per_condition,
                       s.budget.total * s.options.seconds_per_condition / 3600.0,
                       s.options.seconds_per_condition);
  }
  for (const auto& n : s.notes) t += "Note: " + n + ".\n";
  return t;
}

Status WriteSizing(const Dataset& pilot, const Sizing& s, const std::filesystem::path& dir) {
  std::vector<std::string> header = {
      "name", "kind", "seeds", "fingerprint_seeds", "runs_averaged", "detectable_theta"};
  for (const auto& o : pilot.outputs) header.push_back("detectable_change_pct_" + o);
  for (const char* h : {"fingerprint_snr", "target_theta", "meets", "dem_runs", "cpu_s"})
    header.push_back(h);
  std::vector<std::vector<std::string>> rows;
  std::string md = "# DEM work sizing (soilbin-diagnose size)\n\n```\n" +
                   FormatSizingText(pilot, s) + "```\n\n| candidate | S | F | θ_det |";
  for (const auto& o : pilot.outputs) md += fmt::format(" {} change |", o);
  md += " fingerprint S/N | meets | DEM runs | CPU s |\n| --- | ---: | ---: | ---: |";
  for (std::size_t o = 0; o < pilot.outputs.size(); ++o) md += " ---: |";
  md += " ---: | --- | ---: | ---: |\n";
  for (const auto& r : s.rows) {
    double target = 0.0;
    for (const auto& c : s.candidates)
      if (c.name == r.name) target = c.target_theta;
    std::vector<std::string> row = {r.name,
                                    r.kind,
                                    std::to_string(r.seeds),
                                    std::to_string(r.fingerprint_seeds),
                                    std::to_string(r.runs_averaged),
                                    FormatDoubleRoundTrip(r.detectable_theta)};
    for (double c : r.detectable_change_pct) row.push_back(FormatDoubleRoundTrip(c));
    row.push_back(FormatDoubleRoundTrip(r.fingerprint_snr));
    row.push_back(FormatDoubleRoundTrip(target));
    row.push_back(r.meets ? "1" : "0");
    row.push_back(std::to_string(r.dem_runs));
    row.push_back(r.cpu_s >= 0.0 ? FormatDoubleRoundTrip(r.cpu_s) : "");
    rows.push_back(std::move(row));
    md += fmt::format("| {} | {} | {} | {} |", r.name, r.seeds,
                      r.kind == "shift" ? "" : std::to_string(r.fingerprint_seeds),
                      Short(r.detectable_theta));
    for (double c : r.detectable_change_pct) md += fmt::format(" {} % |", Short(c, 3));
    md += fmt::format(" {} | {} | {} | {} |\n", Short(r.fingerprint_snr, 2), r.meets ? "yes" : "",
                      r.dem_runs, r.cpu_s >= 0.0 ? fmt::format("{:.0f}", r.cpu_s) : "");
  }
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(dir / "sizing.csv", io::FormatCsv(header, rows)));
  return WriteFileAtomically(dir / "sizing.md", md);
}

}  // namespace soilbin::diagnose
