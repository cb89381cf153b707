#!/usr/bin/env python3
"""Extrapolates benchmarks/dem/article_cost.sh's measured cost per particle-step to one full
condition of the resolved article bin (docs/resolution.md §7): the half bin of the article's
cross-section (610 x 610 mm, a 450 mm bed at 1340 kg/m3), the length and travel of the sizing
rule for 450 mm/s and 250 mm (soil_bin.h's BinSizing with the lab's steady options), run at the
slowest speed (350 mm/s: the most steps for the stroke) and the deepest depth, bed included.

    article_cost_estimate.py COST_TSV [--speed 350] [--two-thread-speedup 1.9] [--load-factor 1]
        [--sizes 20 18 16 15 14 13 12 11 10]

Per size d: particles N = rho_b L (W/2) H_bed / (rho_s pi/6 E[d^3]) with E[d^3] = 1.01 d^3 (spread
0.1); the time step from the measured bed (0.7 s of settle + relax over its steps), ~ d; the
bed's and the run's particle-steps; the CPU seconds per particle-step of each stage interpolated
in log N between the measured sizes (extrapolated with the slope of the two finest beyond them);
the CPU time of one thread, and the wall time on two threads = CPU / two-thread speed-up. The
costs are user CPU on the shared machine at its load; --load-factor scales them (e.g. to a quiet
machine).
"""
import argparse
import csv
import math

p = argparse.ArgumentParser()
p.add_argument("cost_tsv")
p.add_argument("--speed", type=float, default=350.0)
p.add_argument("--two-thread-speedup", type=float, default=1.9)
p.add_argument("--load-factor", type=float, default=1.0)
p.add_argument("--sizes", type=float, nargs="*", default=[20, 18, 16, 15, 14, 13, 12, 11, 10])
a = p.parse_args()

rows = list(csv.DictReader(open(a.cost_tsv), delimiter="\t"))
meas = sorted(((float(r["d_mm"]), int(float(r["particles"])), int(r["bed_steps"]),
                float(r["bed_cpu_per_ps"]), float(r["run_cpu_per_ps"])) for r in rows),
              reverse=True)
# The measured piece: L = 0.4 m, so N_meas / (0.4 m) particles per metre of the half bin.
rho_b, rho_s, width, bed_h = 1340.0, 2177.0, 0.61, 0.45
v_max, depth, ramp, start_x = 0.45, 0.25, 0.05, 0.30
h, window, force_dt = 0.13, 0.75, 0.01  # lab options: h = round(100 x 0.125) / 100
alpha = math.radians(45.0)
k = 1.0 / math.tan(alpha) + 1.0 / math.tan(math.radians(45.0 - 15.0))
r = k * depth
travel = max(r, 0.5 * v_max * ramp) + v_max * (2 * h + window + force_dt)
front = 0.110 * math.sin(alpha)


def interp(d, col):
    # log-log in d between the measured sizes; beyond them, the slope of the nearest two.
    xs = [math.log(m[0]) for m in meas]
    ys = [math.log(m[col]) for m in meas]
    x = math.log(d)
    for i in range(len(xs) - 1):
        if xs[i] >= x >= xs[i + 1]:
            t = (x - xs[i]) / (xs[i + 1] - xs[i])
            return math.exp(ys[i] + t * (ys[i + 1] - ys[i]))
    i = 0 if x > xs[0] else len(xs) - 2
    s = (ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i])
    return math.exp(ys[i] + s * (x - xs[i]))


d0, _, steps0 = meas[0][0], meas[0][1], meas[0][2]
dt_per_mm = 0.7 / steps0 / d0  # dt ~ d (Rayleigh)
print(f"# sizing: r = {r:.3f} m, travel {travel:.3f} m; speed {a.speed:g} mm/s, depth 250 mm; "
      f"two-thread speed-up {a.two_thread_speedup}, load factor {a.load_factor}")
print("d_mm\tlength_m\tparticles\tdt_s\tbed_steps\trun_steps\tbed_cpu_per_ps\trun_cpu_per_ps"
      "\tcpu_1thread_s\twall_2threads_min\tmemory_GB")
for d in a.sizes:
    dm = d / 1000.0
    length = start_x + travel + front + r + 1.5 * dm
    n = rho_b * length * 0.5 * width * bed_h / (rho_s * math.pi / 6 * 1.01 * dm ** 3)
    dt = dt_per_mm * d
    bed_steps = 0.7 / dt
    run_steps = (travel / (a.speed / 1000.0) + 0.5 * ramp) / dt
    cb, cr = interp(d, 3) * a.load_factor, interp(d, 4) * a.load_factor
    cpu = n * (bed_steps * cb + run_steps * cr)
    mem = n * 16e3 / 1e9  # the bed stage's peak: ~16 kB per particle measured
    print(f"{d:g}\t{length:.3f}\t{n:.0f}\t{dt:.3g}\t{bed_steps:.0f}\t{run_steps:.0f}\t{cb:.3g}\t"
          f"{cr:.3g}\t{cpu:.0f}\t{cpu / a.two_thread_speedup / 60:.1f}\t{mem:.1f}")
