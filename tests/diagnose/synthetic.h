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
#ifndef SOILBIN_TESTS_DIAGNOSE_SYNTHETIC_H_
#define SOILBIN_TESTS_DIAGNOSE_SYNTHETIC_H_

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "soilbin/diagnose/dataset.h"

namespace soilbin::diagnose::testing {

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
};

struct Synthetic {
  Dataset dataset;
  Grid truth;  // The noise-free measured means.
};

inline Synthetic MakeSynthetic(const SyntheticSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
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
    for (std::size_t k = 0; k < d.candidates.size(); ++k) {
      double dd, dr;
      Fingerprint(d.candidates[k].name, v, z, draft, rupture, &dd, &dr);
      d.candidates[k].simulated[0][c] = draft + dd;
      d.candidates[k].simulated[1][c] = rupture + dr;
    }
    if (spec.dem_cv > 0.0) {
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
