#!/usr/bin/env python3
"""Writes the ILLUSTRATIVE tables of the soilbin-diagnose walkthrough (docs/diagnose.md).

The experiment and the baseline are the article's (sample_data/article/). Everything written
here is synthetic: no DEM was run. Each table is the article's DEM result changed by a stated,
physically reasoned formula, so that the walkthrough shows the method on plausible numbers until
`soilbin-dem sweep` produces the real tables (then this script is not needed).

  seed runs      DEM(1 + 1.5 % noise): the run-to-run scatter of other packings
  liquid_bridge  moisture_content 0 -> 0.04 kg/kg: capillary cohesion adds a draft term growing
                 like depth while friction grows like depth^2 (relative +12 % x 150/z), and the
                 cohesive bed breaks out in bigger blocks (rupture +8 %)
  hysteretic_spring  plasticity_ratio 0 -> 0.5: plastic contacts dissipate the load near the
                 tool, so the failure zone shrinks, more where the stress is higher (rupture
                 -10 % x z/175), draft -2 %
  rate_damping   coefficient 0 -> 2000 Pa: draft +10 % x (v/400)^2, rupture -3 % x (v/400)^2
  tool_adhesion  adhesion_stress 0 -> 5000 Pa: draft +4 N x (z/150)^2, rupture unchanged
  confirmation   hysteretic_spring rerun at the value soilbin-diagnose estimated, with a mildly
                 sub-linear response (gain theta^0.9) and 0.5 % common-random-number noise
Usage: make_illustrative.py [CONFIRM_THETA]
"""
import random
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
DEM = HERE.parent / "article" / "dem_results.csv"
HEADER = ("# ILLUSTRATIVE, NOT A DEM RUN: made by sample_data/diagnose/make_illustrative.py from\n"
          "# sample_data/article/dem_results.csv ({what}).\n")


def read_dem():
    rows = []
    for line in DEM.read_text().splitlines():
        if line.startswith("#") or not line.strip() or line.startswith("speed"):
            continue
        v, z, d, r = line.split(",")
        rows.append((v, z, float(d), float(r)))
    return rows


def change(name, v, z, d, r):
    vv, dz = float(v) / 400.0, float(z) / 150.0
    if name == "liquid_bridge":
        return 0.12 * d / dz, 0.08 * r
    if name == "hysteretic_spring":
        return -0.02 * d, -0.10 * r * float(z) / 175.0
    if name == "rate_damping":
        return 0.10 * d * vv * vv, -0.03 * r * vv * vv
    if name == "tool_adhesion":
        return 4.0 * dz * dz, 0.0
    raise ValueError(name)


def write(path, what, rows):
    text = HEADER.format(what=what) + "speed_mm_s,depth_mm,draft_N,rupture_mm2\n"
    for v, z, d, r in rows:
        text += f"{v},{z},{d:.2f},{r:.1f}\n"
    path.write_text(text)


def main():
    dem = read_dem()
    rng = random.Random(20260110)
    for seed in (2, 3):
        rows = [(v, z, d * (1 + 0.015 * rng.gauss(0, 1)), r * (1 + 0.015 * rng.gauss(0, 1)))
                for v, z, d, r in dem]
        write(HERE / f"baseline_seed{seed}.csv", f"seed {seed}: 1.5 % run-to-run noise", rows)
    for name in ("liquid_bridge", "hysteretic_spring", "rate_damping", "tool_adhesion"):
        rows = []
        for v, z, d, r in dem:
            dd, dr = change(name, v, z, d, r)
            rows.append((v, z, (d + dd) * (1 + 0.003 * rng.gauss(0, 1)),
                         (r + dr) * (1 + 0.003 * rng.gauss(0, 1))))
        write(HERE / f"fp_{name}.csv", f"fingerprint of {name} at its reference strength", rows)
    if len(sys.argv) > 1:
        theta = float(sys.argv[1])
        gain = theta ** 0.9
        rows = []
        for v, z, d, r in dem:
            dd, dr = change("hysteretic_spring", v, z, d, r)
            rows.append((v, z, (d + gain * dd) * (1 + 0.005 * rng.gauss(0, 1)),
                         (r + gain * dr) * (1 + 0.005 * rng.gauss(0, 1))))
        write(HERE / "confirm_hysteretic_spring.csv",
              f"hysteretic_spring rerun at theta = {theta:.4g} of the reference", rows)


if __name__ == "__main__":
    main()
