// Synthetic diagnosis datasets with a known truth, for the diagnose tests.
//
// A 3 × 5 speed × depth grid (the sample session's layout). The baseline model is a smooth
// draft and rupture-area surface; each candidate effect has a physically reasoned fingerprint
// (its change of the outputs when switched on at the reference strength θ = 1):
//  - liquid_bridge: capillary cohesion — a cohesion term in the draft grows like the depth while
//    the frictional term grows like its square (the earth-moving equation), so the relative
//    draft increase falls with depth; the cohesive bed breaks out in bigger blocks (rupture +10 %);
//  - hysteretic_spring: plastic normal contact — nearly the same pattern as liquid_bridge, so the
//    two are near-collinear on these outputs (the identifiability test);
//  - rate_damping: viscous contact damping — draft grows with the square of the speed, and the
//    energy it dissipates is not spent throwing soil, so the rupture area shrinks a little;
//  - tool_adhesion: soil sticking to the shank — draft grows with the wetted area and the normal
//    stress on it (∝ depth²), rupture area unchanged.
// The measurement: `replicates` values per condition drawn around the truth with a constant CV,
// summarised as mean, SD (n − 1) and n, exactly as soilbin-session aggregates a session.
//
// Recalibrations (kind recalibration, θ = 1: the parameter 10 % above its calibrated value):
//  - soil_friction: the soil–soil friction coefficient; the passive wedge grows with φ, so the
//    draft rises more at depth (the frictional term ∝ depth² dominates there: the relative rise
//    ∝ depth) and the failure surface reaches further (rupture area up, ∝ √depth);
//  - tool_friction: the soil–tool friction; a near-uniform draft increase from the shear on the
//    shank's face, a little more at speed, rupture nearly unchanged.
// Effects outside every candidate list (`hidden` only):
//  - hardpan: a compacted layer around 175 mm depth (a plough pan); the draft rises where the
//    tine meets it and falls off above and below, the rupture follows the layer's break-out;
//  - viscous_cohesion: a rate-dependent bond that raises the draft exactly as rate_damping does
//    (∝ speed²) but holds the broken soil together, so the rupture area grows (∝ speed²) where
//    rate_damping's shrinks: a look-alike of rate_damping on the draft, not on the ratio of the
//    two outputs (the outside-the-list check).
// The shared offset (`bed_cv`): every DEM table is one bed (packing), whose offset multiplies all
// conditions of an output by (1 + bed_cv·N(0, 1)); the fingerprints share the baseline's bed
// (common random numbers), the seed runs and the "lab" (`lab_on_other_packing`: a session made
// from a DEM run on another packing, as issue 18's blind sessions) each have their own.
#ifndef SOILBIN_TESTS_DIAGNOSE_SYNTHETIC_H_
#define SOILBIN_TESTS_DIAGNOSE_SYNTHETIC_H_

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "soilbin/diagnose/dataset.h"

namespace soilbin::diagnose::testing {

inline bool IsRecalibration(const std::string& name) {
  return name == "soil_friction" || name == "tool_friction";
}

inline const std::vector<std::string>& CandidateNames() {
  static const std::vector<std::string> names{"liquid_bridge", "hysteretic_spring", "rate_damping",
                                              "tool_adhesion"};
  return names;
}

// The change of (draft, rupture) at one condition for candidate `name` at θ = 1.
inline void Fingerprint(const std::string& name, double speed, double depth, double draft,
                        double rupture, double* d_draft, double* d_rupture) {
  const double dz = depth / 150.0, v = speed / 400.0;
  if (name == "liquid_bridge") {
    *d_draft = 0.12 * draft / dz;
    *d_rupture = 0.10 * rupture;
  } else if (name == "hysteretic_spring") {
    *d_draft = 0.12 * draft / dz * (0.9 + 0.1 * v);
    *d_rupture = 0.105 * rupture;
  } else if (name == "rate_damping") {
    *d_draft = 0.12 * draft * v * v;
    *d_rupture = -0.04 * rupture * v * v;
  } else if (name == "soil_friction") {
    *d_draft = 0.10 * draft * dz;
    *d_rupture = 0.12 * rupture * std::sqrt(dz);
  } else if (name == "tool_friction") {
    *d_draft = 0.04 * draft * (0.9 + 0.1 * v);
    *d_rupture = 0.01 * rupture;
  } else if (name == "viscous_cohesion") {
    *d_draft = 0.12 * draft * v * v;
    *d_rupture = 0.04 * rupture * v * v;
  } else if (name == "hardpan") {
    const double bump = std::exp(-std::pow((depth - 175.0) / 35.0, 2));
    *d_draft = 0.15 * draft * bump;
    *d_rupture = -0.06 * rupture * bump;
  } else {  // tool_adhesion
    *d_draft = 5.0 * dz * dz;
    *d_rupture = 0.0;
  }
}

struct SyntheticSpec {
  std::string hidden;  // "" for the null dataset.
  double hidden_theta = 0.0;
  double cv = 0.04;  // Replicate CV of one measurement.
  int replicates = 3;
  std::vector<std::string> candidates = CandidateNames();
  unsigned seed = 1;
  // DEM run-to-run scatter: every simulated table (baseline, seed runs, fingerprints) is one DEM
  // run, its model value times (1 + dem_cv·N(0, 1)), independently (a run with an effect
  // diverges from the baseline like a run on another seed). The measurement has none: it is the
  // lab's, around the noise-free truth.
  double dem_cv = 0.0;
  int seed_runs = 0;
  // More hidden effects (the two-effect case), added to `hidden`.
  std::vector<std::pair<std::string, double>> hidden_more;
  // The shared offset per bed and output (above); 0: none.
  double bed_cv = 0.0;
  // With bed_cv: the fingerprints carry the baseline's within-run noise too (false: they differ
  // from the baseline by the effect only, common random numbers at their best).
  bool fingerprint_noise = true;
  // The measurement is a DEM run on its own packing: its bed offset and within-run noise (dem_cv)
  // are common to its replicates (use reference_is_dem).
  bool lab_on_other_packing = false;
  // A common relative shift of the measured draft (the "shift beyond the scatter" case).
  double lab_draft_shift = 0.0;
};

struct Synthetic {
  Dataset dataset;
  Grid truth;  // The noise-free measured means.
};

inline Synthetic MakeSynthetic(const SyntheticSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  // One offset per bed and output: the baseline's (shared by the fingerprints), each seed run's,
  // the lab's. Drawn first so that the other draws keep their order when bed_cv = 0.
  std::vector<std::vector<double>> bed(2 + spec.seed_runs, std::vector<double>(2, 0.0));
  if (spec.bed_cv > 0.0)
    for (auto& b : bed)
      for (double& x : b) x = spec.bed_cv * normal(rng);
  Synthetic s;
  Dataset& d = s.dataset;
  d.factors = {"speed_mm_s", "depth_mm"};
  d.outputs = {"draft_N", "rupture_mm2"};
  d.output_titles = d.outputs;
  const std::vector<double> speeds{350, 400, 450}, depths{100, 150, 175, 200, 250};
  for (double v : speeds)
    for (double z : depths) {
      Condition c;
      c.factor_values = {fmt::format("{:g}", v), fmt::format("{:g}", z)};
      c.factor_numbers = {v, z};
      c.label = fmt::format("speed_mm_s={:g} depth_mm={:g}", v, z);
      d.conditions.push_back(c);
    }
  const int nc = d.num_conditions();
  d.baseline.assign(2, std::vector<double>(nc));
  d.measured_mean = d.measured_sd = s.truth = d.baseline;
  d.measured_n.assign(2, std::vector<int>(nc, spec.replicates));
  for (const auto& name : spec.candidates) {
    Candidate cand;
    cand.name = name;
    cand.effect = name;
    cand.parameter = "strength";
    cand.baseline_value = 0.0;
    cand.reference_value = 1.0;
    cand.simulated = d.baseline;
    if (IsRecalibration(name)) {  // The friction coefficient 0.5 → 0.55 (+10 %).
      cand.kind = CandidateKind::kRecalibration;
      cand.parameter = "friction";
      cand.baseline_value = 0.5;
      cand.reference_value = 0.55;
    }
    d.candidates.push_back(cand);
  }
  for (int c = 0; c < nc; ++c) {
    const double v = d.conditions[c].factor_numbers[0], z = d.conditions[c].factor_numbers[1];
    const double draft = 20.0 + 0.45 * z + 0.05 * v;
    const double rupture = 15.0 * z + 2.0 * v;
    d.baseline[0][c] = draft;
    d.baseline[1][c] = rupture;
    double truth[2] = {draft, rupture};
    if (!spec.hidden.empty()) {
      double dd, dr;
      Fingerprint(spec.hidden, v, z, draft, rupture, &dd, &dr);
      truth[0] += spec.hidden_theta * dd;
      truth[1] += spec.hidden_theta * dr;
    }
    for (const auto& [name, theta] : spec.hidden_more) {
      double dd, dr;
      Fingerprint(name, v, z, draft, rupture, &dd, &dr);
      truth[0] += theta * dd;
      truth[1] += theta * dr;
    }
    truth[0] *= 1.0 + spec.lab_draft_shift;
    for (std::size_t k = 0; k < d.candidates.size(); ++k) {
      double dd, dr;
      Fingerprint(d.candidates[k].name, v, z, draft, rupture, &dd, &dr);
      d.candidates[k].simulated[0][c] = draft + dd;
      d.candidates[k].simulated[1][c] = rupture + dr;
    }
    if (spec.bed_cv > 0.0) {
      // Each table is one bed: its shared offset times the run's own within-run scatter.
      const auto run = [&](double x, double offset) {
        return x * (1.0 + offset) * (1.0 + spec.dem_cv * normal(rng));
      };
      d.baseline_seeds.resize(spec.seed_runs, Grid(2, std::vector<double>(nc)));
      for (int o = 0; o < 2; ++o) {
        const double model = d.baseline[o][c];
        const double e0 = spec.dem_cv * normal(rng);
        d.baseline[o][c] = model * (1.0 + bed[0][o]) * (1.0 + e0);
        for (int j = 0; j < spec.seed_runs; ++j)
          d.baseline_seeds[j][o][c] = run(model, bed[2 + j][o]);
        for (auto& cand : d.candidates)
          cand.simulated[o][c] = spec.fingerprint_noise
                                     ? run(cand.simulated[o][c], bed[0][o])
                                     : cand.simulated[o][c] * (1.0 + bed[0][o]) * (1.0 + e0);
        if (spec.lab_on_other_packing)
          truth[o] *= (1.0 + bed[1][o]) * (1.0 + spec.dem_cv * normal(rng));
      }
    } else if (spec.dem_cv > 0.0) {
      const auto run = [&](double x) { return x * (1.0 + spec.dem_cv * normal(rng)); };
      d.baseline_seeds.resize(spec.seed_runs, Grid(2, std::vector<double>(nc)));
      for (int o = 0; o < 2; ++o) {
        const double model = d.baseline[o][c];
        d.baseline[o][c] = run(model);
        for (auto& g : d.baseline_seeds) g[o][c] = run(model);
        for (auto& cand : d.candidates) cand.simulated[o][c] = run(cand.simulated[o][c]);
      }
    }
    for (int o = 0; o < 2; ++o) {
      s.truth[o][c] = truth[o];
      double sum = 0.0, sum2 = 0.0;
      for (int j = 0; j < spec.replicates; ++j) {
        const double x = truth[o] * (1.0 + spec.cv * normal(rng));
        sum += x;
        sum2 += x * x;
      }
      const double n = spec.replicates;
      const double mean = sum / n;
      d.measured_mean[o][c] = mean;
      d.measured_sd[o][c] =
          n > 1 ? std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1))) : 0;
    }
  }
  return s;
}

}  // namespace soilbin::diagnose::testing

#endif  // SOILBIN_TESTS_DIAGNOSE_SYNTHETIC_H_
