# The article's soil bin at the finest resolution that runs one condition in about 30 minutes on
# this 2-core machine (docs/resolution.md §7): the article's cross-section (610 x 610 mm, a 450 mm
# bed at 1.34 Mg/m3, the injector shank) at 12 mm particles (coarse-graining factor 12 over
# D60 = 0.98 mm; the article's 3 mm is 3), run as the half against the mirror plane, with the
# active zone, and with the length and travel the sizing rule gives for the article's envelope
# (450 mm/s, 250 mm): a 1.142 m stroke in a 2.221 m bin (the lab's 1.016 m in 1.83 m; the rule
# wants r = 2.73 depths = 683 mm of failure zone ahead of the tool, the lab's bin leaves 514 mm).
#
# COST (estimated, not run: benchmarks/dem/article_cost.sh and article_cost_estimate.py,
# 2026-12-24 15:11-15:34 UTC). Measured on a 0.4 m long piece of this cross-section (the half, the
# full 0.6 s settle + 0.1 s relax, then 35 mm of travel at 350 mm/s, 250 mm deep), one thread,
# nice -n 10, user CPU time at a load average of 6.7-8.5 (three other helpers' jobs):
#   d (mm)  particles  bed s/particle-step  run s/particle-step
#   18      10,840     3.14e-7              4.74e-7
#   15      18,736     3.28e-7              5.63e-7
#   12      36,570     4.03e-7              4.89e-7
# and, at a load of 1.2-1.4 before the others started, 3.09e-7 (18 mm) and 3.52e-7 (15 mm) for the
# run: the load inflates the user time by 1/0.64 (shared cores and caches; the bed stage run with
# OMP_NUM_THREADS=1, as the bed used the model's thread count, not `threads`). Extrapolated to one
# full condition at the slowest speed and the deepest depth (350 mm/s, 250 mm: the most steps):
# 205,300 particles in the half bin, time step 7.2e-5 s (0.2 Rayleigh), bed 9,744 steps + run
# 45,767 steps = 2.0e9 + 9.4e9 particle-steps:
#   quiet machine (x 0.64):  3,460 CPU s on one thread; 30 min on two (speed-up 1.9 of the DEM
#                            core on two threads, docs/dem-engine.md, quiet machine)
#   at load 7-8.5:           5,400 CPU s; 47 min on two threads if they got both cores
# 14 mm would take 17 min (quiet) / 27 min (loaded), 13 mm 23 / 36 min. Peak memory ~2.7 GB (the
# bed stage, 13 kB per particle measured at 12 mm). The active zone is not credited: with the
# wake distance at the failure zone's 0.70 m it freezes perhaps a third of the bed on average
# (the far bed ahead early, the furrow behind late), worth about 10 % (docs/resolution.md §5).
# The bed (~4.6 min on two threads, quiet) is prepared once per seed and shared by the 15
# conditions; a run takes 26, 23 and 20 min at 350, 400 and 450 mm/s (the cost hardly depends on
# the depth), so the sweep is about 5.9 h on a quiet machine, 9 h at load 7-8.5
# (benchmarks/dem/article_bin.sh; not run).
#
# RUN AT 20 mm (this file with diameter 0.020, one thread, 350 mm/s, 250 mm; docs/resolution.md
# §7): 44,474 particles, user 729 s, wall 1,123 s at load 4-7, 572 MB; a 2.8 s steady window
# (draft 353 N), the steady state reached after 63 mm of travel (the rule allows 683 mm); the
# domain check reports every wall, from the coarse bed's creep over the 3.3 s stroke.
#
# MEASURED AT 12 mm (seed 1, 2 threads, nice 10, load 4-7, 2026-12-24; docs/resolution.md §7): the
# bed has 205,308 particles and took 3,004 s wall (about 1,890 CPU s, inflated by two threads
# waiting on a loaded machine); its bulk density was 1,392 kg/m3, 3.9 % above the lab's 1,340 (the
# frictionless preparation packs denser at 12 mm). So the preparation runs at a friction of 0.08
# (session 11, a 0.40 m piece of this cross-section, 36,979 particles, seed 1: preparation friction
# 0 / 0.08 / 0.15 / 0.30 gave 1,387 / 1,345 / 1,310 / 1,260 kg/m3; the piece at 0 is within 0.4 %
# of the full bed's 1,392): expected 1,345, +0.4 %. That bed (a new cache key) has not been
# prepared at full size yet. The run of the condition did not finish in that session.
#
# WHAT IS NOT KNOWN: whether 12 mm is resolved (the half shank, 12.5 mm, is one particle wide; the
# resolution ladder of §4 was not converged at 10 mm on a 40 mm deep bin), and the seed-to-seed CV
# the issue asks for (2 % draft, 5 % rupture): no seed of this file has been run. The band of the
# steady routine is widened to +/-15 % (the reduced bins fail in wedges; the lab's +/-5 % is a
# guess at this size too); the windows are the lab's (0.25 s running average, 0.5 s minimum).
name: soil_bin_article_resolved
physics: soil_bin_physics.yaml
bin: {length: auto, width: 0.61, height: 0.61, mirror_plane: true}
particles: {diameter: 0.012, spread: 0.1}
bed: {target_bulk_density: 1340, height: 0.45, settle_time: 0.6, preparation_friction: 0.08,
      relax_time: 0.1}
tool: {start_x: 0.30, travel: auto, ramp_time: 0.05}
sizing: {max_speed_mm_s: 450, max_depth_mm: 250}
output: {force_interval_s: 0.01, energy_interval_s: 0.01, figures: false}
rupture: {sections: 5}
active_zone: {wake_distance: 0.70}
steady: {tolerance: 0.15}
threads: 2
